fn main() {
    std::process::exit(gearsph::cli::main());
}
