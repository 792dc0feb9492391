//! Helpers shared by the JNI tests.

use std::path::{Path, PathBuf};

/// A JDK tool (`javac`, `java`): from `$JAVA_HOME/bin`, else the `PATH`.
pub fn which(tool: &str) -> Option<PathBuf> {
    if let Some(home) = std::env::var_os("JAVA_HOME") {
        let p = Path::new(&home).join("bin").join(tool);
        if p.exists() {
            return Some(p);
        }
    }
    std::env::var_os("PATH").and_then(|paths| {
        std::env::split_paths(&paths)
            .map(|d| d.join(tool))
            .find(|p| p.exists())
    })
}
