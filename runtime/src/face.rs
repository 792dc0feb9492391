//! The face's channels: the 52 blend shapes of Apple's ARKit set, by name, in one fixed order.
//!
//! This order is the contract between everything that carries a face: the avatar's face shapes
//! (each stored with its index here), clips' face tracks, the planner's non-manual layer, the
//! player's output and the renderer's blend. A weight is 0 (neutral) … 1 (the full shape),
//! blended linearly. The names are the ARKit ones that the Face Units asset pack
//! (`../shared/data/avatar/faceunits01`) and MediaPipe's face blendshapes also use.

/// Number of face channels.
pub const FACE_CHANNELS: usize = 52;

/// The channel names, in channel order (alphabetical, as the ARKit documentation lists them).
pub const FACE_CHANNEL_NAMES: [&str; FACE_CHANNELS] = [
    "browDownLeft",
    "browDownRight",
    "browInnerUp",
    "browOuterUpLeft",
    "browOuterUpRight",
    "cheekPuff",
    "cheekSquintLeft",
    "cheekSquintRight",
    "eyeBlinkLeft",
    "eyeBlinkRight",
    "eyeLookDownLeft",
    "eyeLookDownRight",
    "eyeLookInLeft",
    "eyeLookInRight",
    "eyeLookOutLeft",
    "eyeLookOutRight",
    "eyeLookUpLeft",
    "eyeLookUpRight",
    "eyeSquintLeft",
    "eyeSquintRight",
    "eyeWideLeft",
    "eyeWideRight",
    "jawForward",
    "jawLeft",
    "jawOpen",
    "jawRight",
    "mouthClose",
    "mouthDimpleLeft",
    "mouthDimpleRight",
    "mouthFrownLeft",
    "mouthFrownRight",
    "mouthFunnel",
    "mouthLeft",
    "mouthLowerDownLeft",
    "mouthLowerDownRight",
    "mouthPressLeft",
    "mouthPressRight",
    "mouthPucker",
    "mouthRight",
    "mouthRollLower",
    "mouthRollUpper",
    "mouthShrugLower",
    "mouthShrugUpper",
    "mouthSmileLeft",
    "mouthSmileRight",
    "mouthStretchLeft",
    "mouthStretchRight",
    "mouthUpperUpLeft",
    "mouthUpperUpRight",
    "noseSneerLeft",
    "noseSneerRight",
    "tongueOut",
];

/// One frame of the face: a weight per channel, in [`FACE_CHANNEL_NAMES`] order.
pub type FaceWeights = [f32; FACE_CHANNELS];

/// The neutral face: every weight 0.
pub const NEUTRAL_FACE: FaceWeights = [0.0; FACE_CHANNELS];

/// The channel index of an ARKit name (exact, case-sensitive as ARKit spells them).
pub fn face_channel(name: &str) -> Option<usize> {
    FACE_CHANNEL_NAMES.iter().position(|n| *n == name)
}

/// [`face_channel`] at compile time, for constants: a name that is not a channel fails the build
/// (or panics when called at run time).
pub const fn face_channel_index(name: &str) -> usize {
    let b = name.as_bytes();
    let mut i = 0;
    while i < FACE_CHANNELS {
        let a = FACE_CHANNEL_NAMES[i].as_bytes();
        if a.len() == b.len() {
            let mut k = 0;
            while k < a.len() && a[k] == b[k] {
                k += 1;
            }
            if k == a.len() {
                return i;
            }
        }
        i += 1;
    }
    panic!("not a face channel name")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_are_sorted_unique_and_found() {
        for w in FACE_CHANNEL_NAMES.windows(2) {
            assert!(w[0] < w[1], "{} before {}", w[0], w[1]);
        }
        for (i, n) in FACE_CHANNEL_NAMES.iter().enumerate() {
            assert_eq!(face_channel(n), Some(i));
        }
        assert_eq!(face_channel("jawopen"), None);
        const JAW: usize = face_channel_index("jawOpen");
        assert_eq!(Some(JAW), face_channel("jawOpen"));
    }

    /// The shared Face Units pack has exactly these 52 shapes.
    #[test]
    fn the_face_units_pack_has_every_channel() {
        let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("../../shared/data/avatar/faceunits01");
        let Ok(entries) = std::fs::read_dir(&dir) else {
            println!("skipped: {} not found", dir.display());
            return;
        };
        let mut names: Vec<String> = entries
            .filter_map(|e| {
                let p = e.ok()?.path();
                let stem = p.file_stem()?.to_string_lossy().into_owned();
                (p.extension()? == "target").then_some(stem)
            })
            .collect();
        names.sort();
        assert_eq!(names, FACE_CHANNEL_NAMES.map(String::from).to_vec());
    }
}
