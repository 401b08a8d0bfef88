//! `luz-compare A.png B.png`: one RGBA8 image against another, over every pixel, as one JSON
//! object on stdout (docs/render.md, `comparison`): the pixels compared, how many differ in any
//! channel, the largest difference of a channel in LSB, and FLIP's mean and maximum of B against
//! A (`luz render --backend all` makes the same comparison in process). Exit codes: 0 compared, 2 usage or an image that
//! cannot be read or whose size differs.

use std::path::Path;
use std::process::ExitCode;

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let [a, b] = args.as_slice() else {
        eprintln!("usage: luz-compare A.png B.png (prints one JSON object)");
        return ExitCode::from(2);
    };
    match luz_compare::compare_files(Path::new(a), Path::new(b)) {
        Ok(c) => {
            println!("{}", c.to_json());
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("luz-compare: {e}");
            ExitCode::from(2)
        }
    }
}
