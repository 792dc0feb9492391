//! Converts the MPFB2 base body into the runtime's avatar file.
//!
//! `cargo run -p signpack --example convert_avatar -- /work/shared/data/avatar/mpfb2 assets/avatar/mpfb2-body.srav`

use std::io::Write;
use std::path::PathBuf;

use signpack::import::mpfb::{convert_with_report, AvatarOptions};

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let [src, out] = args.as_slice() else {
        eprintln!("usage: convert_avatar MPFB2_DIR OUT.srav");
        std::process::exit(2);
    };
    let (avatar, report) = match convert_with_report(&PathBuf::from(src), &AvatarOptions::default())
    {
        Ok(r) => r,
        Err(e) => {
            eprintln!("convert_avatar: {e}");
            std::process::exit(1);
        }
    };
    let bytes = avatar.encode();
    let mut z = flate2::write::DeflateEncoder::new(Vec::new(), flate2::Compression::best());
    z.write_all(&bytes).expect("deflate into memory");
    let deflated = z.finish().expect("deflate into memory").len();
    if let Err(e) = std::fs::write(out, &bytes) {
        eprintln!("convert_avatar: {out}: {e}");
        std::process::exit(1);
    }
    println!("{report:#?}");
    println!(
        "{out}: {} joints, {} vertices, {} triangles, {} bytes ({} deflated)",
        avatar.skeleton.len(),
        avatar.mesh.vertex_count(),
        avatar.mesh.triangle_count(),
        bytes.len(),
        deflated
    );
}
