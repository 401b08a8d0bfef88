//! Renders a scene with the reference and writes a binary PPM; prints how long it took.
//!
//! `cargo run --release -p luz-reference --example render -- scenes/practica2.toml out.ppm [supersample]`

use std::io::Write;
use std::time::Instant;

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    if args.len() < 2 {
        eprintln!("usage: render SCENE.toml OUT.ppm [SUPERSAMPLE]");
        std::process::exit(2);
    }
    let scene = luz_scene::load_scene(&args[0]).unwrap_or_else(|e| {
        eprintln!("{e}");
        std::process::exit(1);
    });
    let supersample = args
        .get(2)
        .map_or(1, |s| s.parse().expect("SUPERSAMPLE: a number"));
    let start = Instant::now();
    let img = luz_reference::render(
        &scene,
        &luz_reference::ReferenceOptions {
            supersample,
            ..Default::default()
        },
        &|_| {},
    );
    let took = start.elapsed();
    let rgba = img.to_rgba8();
    let mut out = std::io::BufWriter::new(std::fs::File::create(&args[1]).expect("create OUT"));
    write!(out, "P6\n{} {}\n255\n", img.width, img.height).unwrap();
    for px in rgba.chunks(4) {
        out.write_all(&px[..3]).unwrap();
    }
    println!(
        "{}: {}×{}, supersample {supersample}: {:.3} s",
        args[0],
        img.width,
        img.height,
        took.as_secs_f64()
    );
}
