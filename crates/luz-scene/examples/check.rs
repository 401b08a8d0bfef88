//! Parses scene files and prints what they hold, or why they are rejected.
//!
//! `cargo run -p luz-scene --example check -- scenes/*.toml`

fn main() {
    let mut failed = false;
    for arg in std::env::args().skip(1) {
        match luz_scene::load_scene(&arg) {
            Ok(s) => {
                let c = s.light_counts();
                println!(
                    "{arg}: {}×{}, {} meshes, {} point / {} directional / {} spot lights, fog: {}",
                    s.width,
                    s.height,
                    s.meshes.len(),
                    c.point,
                    c.directional,
                    c.spot,
                    c.fog
                );
            }
            Err(e) => {
                eprintln!("{e}");
                failed = true;
            }
        }
    }
    if failed {
        std::process::exit(1);
    }
}
