//! Gives the shared library its SONAME on Linux: `libgrainkit.so.<ABI>`, the ABI version of
//! `src/ffi/version.rs` (`GK_ABI_VERSION`, also in `grainkit.h` and `gk_abi_version()`), so a
//! program linked against one ABI never loads an incompatible library. `scripts/install.sh`
//! installs the file under that name with the usual symlinks. So that a program linked
//! straight against the build tree runs too, the profile folder (`target/release`) gets the
//! link `libgrainkit.so.<ABI> -> libgrainkit.so` (dangling until the library is built).

fn main() {
    println!("cargo:rerun-if-changed=src/ffi/version.rs");
    let version = std::fs::read_to_string("src/ffi/version.rs").expect("src/ffi/version.rs");
    let abi = version
        .lines()
        .find_map(|l| l.trim().strip_prefix("pub const GK_ABI_VERSION: u32 = "))
        .and_then(|v| v.trim_end_matches(';').trim().parse::<u32>().ok())
        .expect("GK_ABI_VERSION in src/ffi/version.rs");
    if std::env::var("CARGO_CFG_TARGET_OS").as_deref() == Ok("linux") {
        println!("cargo:rustc-cdylib-link-arg=-Wl,-soname,libgrainkit.so.{abi}");
        soname_link(abi);
    }
}

/// `libgrainkit.so.<abi> -> libgrainkit.so` in the profile folder (OUT_DIR is
/// `<profile>/build/grainkit-<hash>/out`); a failure only costs the convenience.
fn soname_link(abi: u32) {
    let Some(out) = std::env::var_os("OUT_DIR") else {
        return;
    };
    let Some(profile) = std::path::Path::new(&out).ancestors().nth(3) else {
        return;
    };
    let link = profile.join(format!("libgrainkit.so.{abi}"));
    if std::fs::symlink_metadata(&link).is_err() {
        #[cfg(unix)]
        let _ = std::os::unix::fs::symlink("libgrainkit.so", &link);
    }
}
