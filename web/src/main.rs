//! `signrt-web`: the browser player. Built for `wasm32-unknown-unknown` it is the page's wasm
//! (`cargo run -p signrt-web --bin signrt-site -- build` builds it and the whole site); on any
//! other target it only says so.

fn main() {
    #[cfg(target_arch = "wasm32")]
    signrt_web::wasm::start();
    #[cfg(not(target_arch = "wasm32"))]
    {
        eprintln!(
            "signrt-web is the browser player, built for wasm32-unknown-unknown. Build the site with\n  \
             cargo run -p signrt-web --bin signrt-site -- build\nand open web/dist/index.html through any static file server (see web/README.md)."
        );
        std::process::exit(2);
    }
}
