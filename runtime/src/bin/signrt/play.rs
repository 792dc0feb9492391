//! `signrt play`: a stub so the binary builds; the real subcommand is another engineer's.

#[derive(clap::Args, Debug)]
pub struct PlayArgs {
    pub text: Option<String>,
}

pub fn run(args: PlayArgs, dict: &[u8]) -> Result<(), String> {
    let _ = (args, dict);
    Err("play: not built yet".into())
}
