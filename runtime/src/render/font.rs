//! Bitmap fonts for the subtitle strip, in one atlas texture:
//!
//! - a 5×7 font for ASCII (lower case is drawn as upper case), drawn for this project: 16 × 6
//!   cells of 6 × 8 pixels for codes 32..=127 at the top left; code 127 is a solid block the
//!   strip background samples;
//! - 16×16 glyphs of every Han character of the default dictionary ([`CJK_GLYPHS`], generated
//!   offline from Droid Sans Fallback, Apache-2.0, by `cjk_glyphs.py`), in 17 × 17 cells below.
//!
//! Characters with neither are not drawn as such: the subtitle code shows their pinyin or the
//! gloss instead (see [`has_glyph`]).

#[path = "cjk_glyphs.rs"]
mod cjk_glyphs;
pub use cjk_glyphs::CJK_GLYPHS;

/// Glyph cell size in the atlas (5×7 glyph plus one pixel of spacing right and below).
pub const CELL_W: usize = 6;
pub const CELL_H: usize = 8;
pub const ATLAS_COLS: usize = 16;
pub const ATLAS_ROWS: usize = 6;
/// Size of a CJK glyph and of its cell in the atlas (one pixel of spacing).
pub const CJK_SIZE: usize = 16;
pub const CJK_PITCH: usize = CJK_SIZE + 1;
pub const ATLAS_W: usize = 256;
const ASCII_H: usize = CELL_H * ATLAS_ROWS;
pub const CJK_COLS: usize = ATLAS_W / CJK_PITCH;
pub const ATLAS_H: usize = ASCII_H + CJK_GLYPHS.len().div_ceil(CJK_COLS) * CJK_PITCH;
const _: () = assert!(CELL_W * ATLAS_COLS <= ATLAS_W);
// The table is sorted for binary search (checked in a test) and small.
const _: () = assert!(CJK_GLYPHS.len() <= 1024);

/// What draws a character.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Glyph {
    /// A 5×7 cell (its code).
    Ascii(u8),
    /// A 16×16 CJK glyph (its index in [`CJK_GLYPHS`]).
    Cjk(usize),
}

/// The glyph for `c`, if the atlas has one (ASCII letters in either case).
pub fn glyph(c: char) -> Option<Glyph> {
    if c.is_ascii() {
        let u = c.to_ascii_uppercase();
        return GLYPHS
            .iter()
            .any(|(g, _)| *g == u)
            .then_some(Glyph::Ascii(u as u8));
    }
    CJK_GLYPHS
        .binary_search_by_key(&c, |(g, _)| *g)
        .ok()
        .map(Glyph::Cjk)
}

/// Whether the strip can draw `c`.
pub fn has_glyph(c: char) -> bool {
    glyph(c).is_some()
}

/// Top-left pixel of CJK glyph `i` in the atlas.
pub fn cjk_origin(i: usize) -> (usize, usize) {
    (
        (i % CJK_COLS) * CJK_PITCH,
        ASCII_H + (i / CJK_COLS) * CJK_PITCH,
    )
}
/// The solid cell.
pub const SOLID: u8 = 127;

#[rustfmt::skip]
const GLYPHS: &[(char, [&str; 7])] = &[
    (' ', [".....", ".....", ".....", ".....", ".....", ".....", "....."]),
    ('!', ["..#..", "..#..", "..#..", "..#..", "..#..", ".....", "..#.."]),
    ('"', [".#.#.", ".#.#.", ".....", ".....", ".....", ".....", "....."]),
    ('#', [".#.#.", "#####", ".#.#.", ".#.#.", ".#.#.", "#####", ".#.#."]),
    ('\'', ["..#..", "..#..", ".....", ".....", ".....", ".....", "....."]),
    ('(', ["...#.", "..#..", ".#...", ".#...", ".#...", "..#..", "...#."]),
    (')', [".#...", "..#..", "...#.", "...#.", "...#.", "..#..", ".#..."]),
    ('*', [".....", "#.#.#", ".###.", "#####", ".###.", "#.#.#", "....."]),
    ('+', [".....", "..#..", "..#..", "#####", "..#..", "..#..", "....."]),
    (',', [".....", ".....", ".....", ".....", "..##.", "...#.", "..#.."]),
    ('-', [".....", ".....", ".....", "#####", ".....", ".....", "....."]),
    ('.', [".....", ".....", ".....", ".....", ".....", ".##..", ".##.."]),
    ('/', ["....#", "....#", "...#.", "..#..", ".#...", "#....", "#...."]),
    ('0', [".###.", "#...#", "#..##", "#.#.#", "##..#", "#...#", ".###."]),
    ('1', ["..#..", ".##..", "..#..", "..#..", "..#..", "..#..", ".###."]),
    ('2', [".###.", "#...#", "....#", "...#.", "..#..", ".#...", "#####"]),
    ('3', ["####.", "....#", "....#", ".###.", "....#", "....#", "####."]),
    ('4', ["...#.", "..##.", ".#.#.", "#..#.", "#####", "...#.", "...#."]),
    ('5', ["#####", "#....", "####.", "....#", "....#", "#...#", ".###."]),
    ('6', [".###.", "#....", "#....", "####.", "#...#", "#...#", ".###."]),
    ('7', ["#####", "....#", "...#.", "..#..", ".#...", ".#...", ".#..."]),
    ('8', [".###.", "#...#", "#...#", ".###.", "#...#", "#...#", ".###."]),
    ('9', [".###.", "#...#", "#...#", ".####", "....#", "....#", ".###."]),
    (':', [".....", ".##..", ".##..", ".....", ".##..", ".##..", "....."]),
    (';', [".....", ".##..", ".##..", ".....", ".##..", "..#..", ".#..."]),
    ('<', ["...#.", "..#..", ".#...", "#....", ".#...", "..#..", "...#."]),
    ('=', [".....", ".....", "#####", ".....", "#####", ".....", "....."]),
    ('>', [".#...", "..#..", "...#.", "....#", "...#.", "..#..", ".#..."]),
    ('?', [".###.", "#...#", "....#", "...#.", "..#..", ".....", "..#.."]),
    ('A', [".###.", "#...#", "#...#", "#####", "#...#", "#...#", "#...#"]),
    ('B', ["####.", "#...#", "#...#", "####.", "#...#", "#...#", "####."]),
    ('C', [".###.", "#...#", "#....", "#....", "#....", "#...#", ".###."]),
    ('D', ["####.", "#...#", "#...#", "#...#", "#...#", "#...#", "####."]),
    ('E', ["#####", "#....", "#....", "####.", "#....", "#....", "#####"]),
    ('F', ["#####", "#....", "#....", "####.", "#....", "#....", "#...."]),
    ('G', [".###.", "#...#", "#....", "#.###", "#...#", "#...#", ".####"]),
    ('H', ["#...#", "#...#", "#...#", "#####", "#...#", "#...#", "#...#"]),
    ('I', [".###.", "..#..", "..#..", "..#..", "..#..", "..#..", ".###."]),
    ('J', ["..###", "...#.", "...#.", "...#.", "...#.", "#..#.", ".##.."]),
    ('K', ["#...#", "#..#.", "#.#..", "##...", "#.#..", "#..#.", "#...#"]),
    ('L', ["#....", "#....", "#....", "#....", "#....", "#....", "#####"]),
    ('M', ["#...#", "##.##", "#.#.#", "#.#.#", "#...#", "#...#", "#...#"]),
    ('N', ["#...#", "#...#", "##..#", "#.#.#", "#..##", "#...#", "#...#"]),
    ('O', [".###.", "#...#", "#...#", "#...#", "#...#", "#...#", ".###."]),
    ('P', ["####.", "#...#", "#...#", "####.", "#....", "#....", "#...."]),
    ('Q', [".###.", "#...#", "#...#", "#...#", "#.#.#", "#..#.", ".##.#"]),
    ('R', ["####.", "#...#", "#...#", "####.", "#.#..", "#..#.", "#...#"]),
    ('S', [".####", "#....", "#....", ".###.", "....#", "....#", "####."]),
    ('T', ["#####", "..#..", "..#..", "..#..", "..#..", "..#..", "..#.."]),
    ('U', ["#...#", "#...#", "#...#", "#...#", "#...#", "#...#", ".###."]),
    ('V', ["#...#", "#...#", "#...#", "#...#", "#...#", ".#.#.", "..#.."]),
    ('W', ["#...#", "#...#", "#...#", "#.#.#", "#.#.#", "#.#.#", ".#.#."]),
    ('X', ["#...#", "#...#", ".#.#.", "..#..", ".#.#.", "#...#", "#...#"]),
    ('Y', ["#...#", "#...#", ".#.#.", "..#..", "..#..", "..#..", "..#.."]),
    ('Z', ["#####", "....#", "...#.", "..#..", ".#...", "#....", "#####"]),
    ('[', [".###.", ".#...", ".#...", ".#...", ".#...", ".#...", ".###."]),
    ('\\', ["#....", "#....", ".#...", "..#..", "...#.", "....#", "....#"]),
    (']', [".###.", "...#.", "...#.", "...#.", "...#.", "...#.", ".###."]),
    ('_', [".....", ".....", ".....", ".....", ".....", ".....", "#####"]),
    ('~', [".....", ".....", ".#...", "#.#.#", "...#.", ".....", "....."]),
];

/// The ASCII atlas cell used for `c` ('?' for a character without a 5×7 glyph).
pub fn cell_of(c: char) -> u8 {
    match glyph(c) {
        Some(Glyph::Ascii(code)) => code,
        _ => b'?',
    }
}

/// Top-left pixel of a code's cell in the atlas.
pub fn cell_origin(code: u8) -> (usize, usize) {
    let i = (code.clamp(32, 127) - 32) as usize;
    ((i % ATLAS_COLS) * CELL_W, (i / ATLAS_COLS) * CELL_H)
}

/// The atlas as RGBA8 (white, alpha = coverage), rows top to bottom.
pub fn atlas_rgba() -> Vec<u8> {
    let mut px = vec![0u8; ATLAS_W * ATLAS_H * 4];
    let mut set = |x: usize, y: usize| {
        let o = (y * ATLAS_W + x) * 4;
        px[o..o + 4].copy_from_slice(&[255, 255, 255, 255]);
    };
    for (c, rows) in GLYPHS {
        let (ox, oy) = cell_origin(*c as u8);
        for (y, row) in rows.iter().enumerate() {
            for (x, b) in row.bytes().enumerate() {
                if b == b'#' {
                    set(ox + x, oy + y);
                }
            }
        }
    }
    for (i, (_, rows)) in CJK_GLYPHS.iter().enumerate() {
        let (ox, oy) = cjk_origin(i);
        for (y, row) in rows.iter().enumerate() {
            for x in 0..CJK_SIZE {
                if row & (0x8000 >> x) != 0 {
                    set(ox + x, oy + y);
                }
            }
        }
    }
    let (ox, oy) = cell_origin(SOLID);
    for y in 0..CELL_H {
        for x in 0..CELL_W {
            set(ox + x, oy + y);
        }
    }
    px
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn glyphs_are_5x7_and_unique() {
        for (i, (c, rows)) in GLYPHS.iter().enumerate() {
            assert!(rows.iter().all(|r| r.len() == 5), "{c:?}");
            assert!(!GLYPHS[..i].iter().any(|(d, _)| d == c), "{c:?} twice");
        }
        assert_eq!(cell_of('a'), b'A');
        assert_eq!(cell_of('中'), b'?');
        let a = atlas_rgba();
        assert_eq!(a.len(), ATLAS_W * ATLAS_H * 4);
        // 'A' top row is .###.
        let (ox, oy) = cell_origin(b'A');
        let alpha = |x: usize, y: usize| a[((oy + y) * ATLAS_W + ox + x) * 4 + 3];
        assert_eq!([alpha(0, 0), alpha(1, 0), alpha(4, 0)], [0, 255, 0]);
    }

    #[test]
    fn cjk_table_is_sorted_and_every_glyph_has_ink() {
        assert!(CJK_GLYPHS.windows(2).all(|w| w[0].0 < w[1].0));
        let a = atlas_rgba();
        for (i, (c, rows)) in CJK_GLYPHS.iter().enumerate() {
            let set: u32 = rows.iter().map(|r| r.count_ones()).sum();
            assert!(set >= 6, "{c:?} has {set} pixels");
            assert_eq!(glyph(*c), Some(Glyph::Cjk(i)));
            // The atlas holds exactly these pixels.
            let (ox, oy) = cjk_origin(i);
            let inked = (0..CJK_SIZE * CJK_SIZE)
                .filter(|k| a[((oy + k / CJK_SIZE) * ATLAS_W + ox + k % CJK_SIZE) * 4 + 3] == 255)
                .count();
            assert_eq!(inked as u32, set, "{c:?}");
        }
        assert!(cjk_origin(CJK_GLYPHS.len() - 1).1 + CJK_SIZE <= ATLAS_H);
        assert_eq!(glyph('你').map(|g| matches!(g, Glyph::Cjk(_))), Some(true));
        assert_eq!(glyph('a'), Some(Glyph::Ascii(b'A')));
        assert_eq!(glyph('é'), None);
        // 北 is not a dictionary word (it is spelled B-E-I).
        assert_eq!(glyph('北'), None);
    }

    /// Every Han character of every entry of the embedded default dictionary's lexicon (words,
    /// synonyms, function words) has a glyph: a signed Chinese word is always readable.
    #[test]
    fn every_dictionary_character_has_a_glyph() {
        let bytes = include_bytes!(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../assets/default.sign"
        ));
        let archive = crate::format::Archive::open(bytes).expect("default archive");
        let lex = crate::lexicon::Lexicon::parse(archive.lexicon_bytes().expect("lexicon"))
            .expect("lexicon parses");
        let mut han = 0;
        let mut missing = Vec::new();
        for i in 0..lex.len() {
            let w = lex.word(crate::lexicon::WordId(i as u32)).expect("entry");
            for c in w.form.chars().filter(|c| !c.is_ascii()) {
                han += 1;
                if !has_glyph(c) {
                    missing.push((w.form.to_string(), c));
                }
            }
        }
        assert!(
            han > 100,
            "the default lexicon has {han} non-ASCII characters"
        );
        assert!(
            missing.is_empty(),
            "no glyph for {missing:?}: run runtime/src/render/cjk_glyphs.py"
        );
    }
}
