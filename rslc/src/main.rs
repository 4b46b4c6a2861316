//! The `rslc` command: see [`rslc::run_command`].

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let (code, out, err) = rslc::run_command(&args);
    print!("{out}");
    eprint!("{err}");
    std::process::exit(code);
}
