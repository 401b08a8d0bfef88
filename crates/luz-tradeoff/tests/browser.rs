//! tradeoff.html in a real browser: headless Chromium, driven through chromedriver (WebDriver),
//! with JavaScript turned off, shows every chart and every variant's image and difference
//! (each decoded: a natural width), the scene's table, and runs no script.
//!
//! Needs Debian's `chromium` and `chromium-driver`; without them the test fails under CI and is
//! skipped, saying so, elsewhere.

use std::path::Path;
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

use clap::Parser;
use fantoccini::{ClientBuilder, Locator, wd::Capabilities};
use luz_tradeoff::run::{Args, run};

#[derive(Parser)]
struct Cli {
    #[command(flatten)]
    args: Args,
}

/// chromedriver, stopped when dropped.
struct Driver(Child);

impl Drop for Driver {
    fn drop(&mut self) {
        let _ = self.0.kill();
        let _ = self.0.wait();
    }
}

/// `chromedriver` on a free port, once it answers; `None` when it or Chromium is not installed.
fn chromedriver() -> Option<(Driver, String)> {
    let installed = |tool: &str| {
        Command::new(tool)
            .arg("--version")
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .status()
            .is_ok_and(|s| s.success())
    };
    if !installed("chromedriver") || !installed("chromium") {
        return None;
    }
    let port = std::net::TcpListener::bind("127.0.0.1:0")
        .and_then(|l| l.local_addr())
        .map(|a| a.port())
        .expect("a free port");
    let child = Command::new("chromedriver")
        .arg(format!("--port={port}"))
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .expect("chromedriver starts");
    let driver = Driver(child);
    let start = Instant::now();
    while std::net::TcpStream::connect(("127.0.0.1", port)).is_err() {
        assert!(
            start.elapsed() < Duration::from_secs(20),
            "chromedriver did not listen on port {port}"
        );
        std::thread::sleep(Duration::from_millis(50));
    }
    Some((driver, format!("http://127.0.0.1:{port}")))
}

/// A small run: practica2 at 160 × 120, two tiers, a sequence of two configurations.
fn tradeoff_run(out: &Path) {
    let scene = luz_test_support::path("scenes/practica2.toml");
    let cli = Cli::try_parse_from([
        "tradeoff",
        "--scene",
        scene.to_str().unwrap(),
        "--size",
        "160x120",
        "--tiers",
        "fragment,reference",
        "--frames",
        "1",
        "--no-scaling",
        "--sequence-length",
        "2",
        "--out",
        out.to_str().unwrap(),
    ])
    .unwrap();
    run(&cli.args, &luz_test_support::root()).unwrap_or_else(|e| panic!("{e}"));
}

/// An image's `naturalWidth`: 0 until it is decoded. fantoccini reads a property as a string;
/// a number comes back as `NotW3C` with its value.
async fn natural_width(img: &fantoccini::elements::Element) -> Option<f64> {
    match img.prop("naturalWidth").await {
        Ok(Some(text)) => text.parse().ok(),
        Err(fantoccini::error::CmdError::NotW3C(serde_json::Value::Number(n))) => n.as_f64(),
        _ => None,
    }
}

#[tokio::test(flavor = "current_thread")]
async fn the_report_page_shows_every_image_in_a_browser_without_javascript() {
    let Some((_driver, url)) = chromedriver() else {
        assert!(
            std::env::var_os("CI").is_none(),
            "chromium and chromedriver are needed: apt-get install -y chromium chromium-driver"
        );
        eprintln!(
            "skipped: no chromium or chromedriver (apt-get install -y chromium chromium-driver)"
        );
        return;
    };
    let out = tempfile::tempdir().unwrap();
    tradeoff_run(out.path());
    let mut caps = Capabilities::new();
    caps.insert(
        "goog:chromeOptions".into(),
        serde_json::json!({
            "args": ["--headless=new", "--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage"],
            "prefs": { "profile.managed_default_content_settings.javascript": 2 },
        }),
    );
    let client = ClientBuilder::new(hyper_util::client::legacy::connect::HttpConnector::new())
        .capabilities(caps)
        .connect(&url)
        .await
        .expect("a WebDriver session");
    let page = format!("file://{}", out.path().join("tradeoff.html").display());
    client.goto(&page).await.unwrap();
    assert_eq!(client.title().await.unwrap(), "luz tradeoff");
    assert!(
        client
            .find_all(Locator::Css("script"))
            .await
            .unwrap()
            .is_empty()
    );
    let images = client.find_all(Locator::Css("img")).await.unwrap();
    let mut shown = Vec::new();
    for img in &images {
        let src = img.attr("src").await.unwrap().unwrap_or_default();
        let width = natural_width(img).await;
        assert!(
            width.is_some_and(|w| w > 0.0),
            "{src}: not decoded (naturalWidth {width:?})"
        );
        assert!(img.is_displayed().await.unwrap(), "{src} hidden");
        shown.push(src);
    }
    for file in [
        "practica2-chart.svg",
        "practica2-sequence.svg",
        "practica2-fragment.png",
        "practica2-fragment-difference.png",
        "practica2-fragment-uber-difference.png",
        "practica2-fragment-override-difference.png",
        "practica2-reference.png",
    ] {
        assert!(
            shown.iter().any(|s| s == file),
            "{file} not shown: {shown:?}"
        );
    }
    // The tiers' table: a header and a row per variant (fragment's 6, the reference).
    let rows = client
        .find_all(Locator::Css("h2#practica2 ~ table:first-of-type tr"))
        .await;
    assert_eq!(rows.unwrap().len(), 1 + 7);
    client.close().await.unwrap();
}
