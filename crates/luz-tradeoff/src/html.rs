//! `tradeoff.html`: one page a person reads at a glance, without JavaScript. Per scene its chart,
//! its table and each variant's image beside its difference from the reference; then the
//! scaling charts and the sequence study. The images and charts are the files beside it.

use std::fmt::Write;

use crate::report::{Report, Row, SKIPPED};

/// How much a difference image multiplies each channel's difference (1 LSB shows as 8).
pub const DIFFERENCE_GAIN: u8 = 8;

/// `text` safe inside HTML text and attribute values.
pub fn escape(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for c in text.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&#39;"),
            c => out.push(c),
        }
    }
    out
}

/// A file name as a relative URL: every byte but the unreserved ones (letters, digits, `-`,
/// `.`, `_`, `~`) percent-encoded, so that `#`, `?`, `%` or a space in a scene's name stay
/// part of the file's name.
pub fn url_of(file: &str) -> String {
    let mut out = String::with_capacity(file.len());
    for b in file.bytes() {
        if b.is_ascii_alphanumeric() || b"-._~".contains(&b) {
            out.push(char::from(b));
        } else {
            out.push_str(&format!("%{b:02X}"));
        }
    }
    out
}

const STYLE: &str = "body{font-family:sans-serif;margin:2em;max-width:1400px}\
table{border-collapse:collapse;margin:1em 0}td,th{border:1px solid #bbb;padding:2px 8px;\
text-align:right}td:first-child,th:first-child{text-align:left}\
figure{display:inline-block;margin:0 1em 1em 0;vertical-align:top}\
figure img{max-width:320px;image-rendering:pixelated}img.chart{max-width:100%}";

/// The page. `scenes` are the scenes of the tiers study, in order; a chart is linked when
/// `charts` names its file (`<stem>.svg`).
pub fn page(report: &Report, scenes: &[String], charts: &[String]) -> String {
    let mut out = String::new();
    let _ = write!(
        out,
        "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n\
         <title>luz tradeoff</title>\n<style>{STYLE}</style>\n</head>\n<body>\n\
         <h1>luz tradeoff</h1>\n<p>{}</p>\n",
        escape(&report.heading())
    );
    let chart = |out: &mut String, stem: &str, alt: &str| {
        let file = format!("{stem}.svg");
        if charts.contains(&file) {
            let _ = writeln!(
                out,
                "<p><img class=\"chart\" src=\"{}\" alt=\"{}\"></p>",
                url_of(&file),
                escape(alt)
            );
        }
    };
    for scene in scenes {
        let rows: Vec<&Row> = report
            .rows
            .iter()
            .filter(|r| r.key.study == "tiers" && &r.key.scene == scene)
            .collect();
        let _ = writeln!(out, "<h2 id=\"{0}\">{0}</h2>", escape(scene));
        chart(
            &mut out,
            &format!("{scene}-chart"),
            &format!("{scene}: frame time against image error"),
        );
        out.push_str(&tier_table(&rows));
        out.push_str(&gallery(&rows));
    }
    out.push_str("<h2 id=\"scaling\">Scaling</h2>\n");
    chart(
        &mut out,
        "scaling-lights",
        "frame time against point lights",
    );
    chart(&mut out, "scaling-pixels", "frame time against pixels");
    if !report.sequence.is_empty() || !report.sequence_skipped.is_empty() {
        out.push_str("<h2 id=\"sequence\">The sequence study</h2>\n");
        for scene in scenes {
            chart(
                &mut out,
                &format!("{scene}-sequence"),
                &format!("{scene}: the sequence's time against frames a configuration"),
            );
        }
        out.push_str(&sequence_table(report));
    }
    out.push_str("</body>\n</html>\n");
    out
}

fn tier_table(rows: &[&Row]) -> String {
    let mut out = String::from(
        "<table>\n<tr><th>variant</th><th>size</th><th>frame ms</th><th>to 1st frame ms</th>\
         <th>image error mean / max LSB</th><th>FLIP mean</th><th>pareto</th></tr>\n",
    );
    for r in rows {
        let error = match (r.image_mean_abs_lsb, r.image_max_abs_lsb) {
            (Some(mean), Some(max)) => format!("{mean:.3} / {max}"),
            _ => "-".into(),
        };
        let flip = r.flip_mean.map_or("-".into(), |f| format!("{f:.4}"));
        let _ = writeln!(
            out,
            "<tr><td>{}</td><td>{}x{}</td><td>{:.3}</td><td>{:.1}</td><td>{}</td><td>{}</td>\
             <td>{}</td></tr>",
            escape(&r.label()),
            r.key.width,
            r.key.height,
            r.frame_ms,
            r.to_first_frame_ms,
            error,
            flip,
            if r.pareto { "yes" } else { "" }
        );
    }
    out.push_str("</table>\n");
    out
}

/// Each variant's image and its difference from the reference, side by side.
fn gallery(rows: &[&Row]) -> String {
    let mut out = String::new();
    for r in rows {
        let Some(image) = &r.image else { continue };
        let label = escape(&r.label());
        let _ = write!(
            out,
            "<figure><img src=\"{}\" alt=\"{label}\">",
            url_of(image)
        );
        let caption = match &r.difference_image {
            Some(diff) => {
                let _ = write!(
                    out,
                    "<img src=\"{}\" alt=\"{label}: difference from the reference\">",
                    url_of(diff)
                );
                format!("{label} (difference × {DIFFERENCE_GAIN})")
            }
            None => label,
        };
        let _ = writeln!(out, "<figcaption>{caption}</figcaption></figure>");
    }
    out
}

fn sequence_table(report: &Report) -> String {
    let row = |tag: &str, cells: &[String]| {
        let cells: String = cells
            .iter()
            .map(|c| format!("<{tag}>{}</{tag}>", escape(c)))
            .collect();
        format!("<tr>{cells}</tr>\n")
    };
    let mut out = String::from("<table>\n");
    out.push_str(&row("th", &crate::sequence::header()));
    for r in &report.sequence {
        out.push_str(&row("td", &r.cells()));
    }
    out.push_str("</table>\n<ul>\n");
    for c in &report.crossovers {
        let _ = writeln!(out, "<li>{}</li>", escape(&c.sentence()));
    }
    for name in &report.sequence_skipped {
        let _ = writeln!(out, "<li>{}: {}</li>", escape(name), escape(SKIPPED));
    }
    out.push_str("</ul>\n");
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_file_name_is_a_url_that_names_it() {
        assert_eq!(url_of("a#b?c%41 d-e_f.png"), "a%23b%3Fc%2541%20d-e_f.png");
        assert_eq!(url_of("é.svg"), "%C3%A9.svg");
    }

    #[test]
    fn text_is_escaped() {
        assert_eq!(
            escape("<a href=\"x\">&'</a>"),
            "&lt;a href=&quot;x&quot;&gt;&amp;&#39;&lt;/a&gt;"
        );
    }
}
