//! The subtitle strip's fonts: two subsets embedded in the binary, made by
//! `fonts/subset_fonts.py` from free fonts, and (with the `render` feature) their glyphs
//! rasterised anti-aliased by `fontdue` into one atlas when the renderer is built:
//!
//! - `fonts/subtitle-latin.ttf`: DejaVu Sans Bold, printable ASCII (18.6 KB);
//! - `fonts/subtitle-cjk.ttf`: Droid Sans Fallback (Apache-2.0), the Han characters of the
//!   default dictionary (310 KB).
//!
//! Characters with neither are not drawn as such: the subtitle code shows their pinyin or the
//! gloss instead (see [`has_glyph`]).

#[path = "fonts/subtitle_chars.rs"]
mod subtitle_chars;
pub use subtitle_chars::CJK_CHARS;

/// The embedded font files.
pub static LATIN_TTF: &[u8] = include_bytes!("fonts/subtitle-latin.ttf");
pub static CJK_TTF: &[u8] = include_bytes!("fonts/subtitle-cjk.ttf");

/// Whether the strip can draw `c`: printable ASCII, or a Han character of the CJK subset.
pub fn has_glyph(c: char) -> bool {
    (' '..='~').contains(&c) || CJK_CHARS.binary_search(&c).is_ok()
}

/// Every character the atlas holds, ASCII first.
pub fn all_chars() -> impl Iterator<Item = char> {
    (' '..='~').chain(CJK_CHARS.iter().copied())
}

#[cfg(feature = "render")]
pub use atlas::{Atlas, GlyphBox, ATLAS_PX};

#[cfg(feature = "render")]
mod atlas {
    use super::*;

    /// The em size (pixels) glyphs are rasterised at; the strip scales them with linear
    /// filtering (the text is 40 px high in a 800 px high picture). At 32 px the RGBA atlas of
    /// the 1,921 Han characters of the dictionary (issue #22) and ASCII is 1024 × 2008 (8.2 MB of
    /// texture; 684 rows for the 581-entry dictionary before it): within the 2048 rows that
    /// the weakest GLES 2 GPU this runs on allows (the Raspberry Pi's VideoCore IV).
    pub const ATLAS_PX: f32 = 32.0;
    const ATLAS_W: usize = 1024;

    /// Where a glyph is in the atlas and how it sits on the baseline (pixels at [`ATLAS_PX`]).
    #[derive(Clone, Copy, Debug, PartialEq)]
    pub struct GlyphBox {
        pub x: u16,
        pub y: u16,
        pub w: u16,
        pub h: u16,
        /// Left edge from the pen position, bottom edge above the baseline.
        pub xmin: f32,
        pub ymin: f32,
        pub advance: f32,
    }

    /// The glyphs of [`all_chars`] in one alpha texture; a solid 4×4 block at (0, 0) for the
    /// strip's background.
    pub struct Atlas {
        pub width: usize,
        pub height: usize,
        pub alpha: Vec<u8>,
        /// Height of capitals above the baseline.
        pub cap_height: f32,
        glyphs: Vec<(char, GlyphBox)>,
    }

    impl Atlas {
        /// Rasterise every glyph (about 700; a few milliseconds) and pack them in shelves.
        pub fn build() -> Atlas {
            let settings = fontdue::FontSettings {
                scale: ATLAS_PX,
                ..fontdue::FontSettings::default()
            };
            let latin = fontdue::Font::from_bytes(LATIN_TTF, settings)
                .expect("the embedded Latin font parses");
            let cjk =
                fontdue::Font::from_bytes(CJK_TTF, settings).expect("the embedded CJK font parses");
            let mut rasters = Vec::new();
            for c in all_chars() {
                let font = if c.is_ascii() { &latin } else { &cjk };
                let (m, bitmap) = font.rasterize(c, ATLAS_PX);
                rasters.push((c, m, bitmap));
            }
            // Shelf packing, one pixel of padding around each glyph.
            let (mut x, mut y, mut shelf) = (6usize, 0usize, 6usize);
            let mut glyphs = Vec::with_capacity(rasters.len());
            for (c, m, _) in &rasters {
                let (w, h) = (m.width + 2, m.height + 2);
                if x + w > ATLAS_W {
                    x = 0;
                    y += shelf;
                    shelf = 0;
                }
                glyphs.push((
                    *c,
                    GlyphBox {
                        x: (x + 1) as u16,
                        y: (y + 1) as u16,
                        w: m.width as u16,
                        h: m.height as u16,
                        xmin: m.xmin as f32,
                        ymin: m.ymin as f32,
                        advance: m.advance_width,
                    },
                ));
                x += w;
                shelf = shelf.max(h);
            }
            let height = (y + shelf).next_multiple_of(4);
            let mut alpha = vec![0u8; ATLAS_W * height];
            for row in alpha.chunks_exact_mut(ATLAS_W).take(4) {
                row[..4].fill(255);
            }
            for ((_, g), (_, m, bitmap)) in glyphs.iter().zip(&rasters) {
                for r in 0..m.height {
                    let at = (g.y as usize + r) * ATLAS_W + g.x as usize;
                    alpha[at..at + m.width]
                        .copy_from_slice(&bitmap[r * m.width..(r + 1) * m.width]);
                }
            }
            let cap_height = glyphs
                .iter()
                .find(|(c, _)| *c == 'H')
                .map_or(ATLAS_PX * 0.7, |(_, g)| g.ymin + g.h as f32);
            glyphs.sort_by_key(|g| g.0);
            Atlas {
                width: ATLAS_W,
                height,
                alpha,
                cap_height,
                glyphs,
            }
        }

        /// The glyph of `c`, if the atlas has it.
        pub fn glyph(&self, c: char) -> Option<&GlyphBox> {
            self.glyphs
                .binary_search_by_key(&c, |g| g.0)
                .ok()
                .map(|i| &self.glyphs[i].1)
        }

        /// Advance of `c` at [`ATLAS_PX`] (a missing character advances like a space).
        pub fn advance(&self, c: char) -> f32 {
            self.glyph(c)
                .or_else(|| self.glyph(' '))
                .map_or(ATLAS_PX * 0.3, |g| g.advance)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn character_list_is_sorted_han() {
        assert!(CJK_CHARS.windows(2).all(|w| w[0] < w[1]));
        assert!(CJK_CHARS.iter().all(|c| !c.is_ascii()));
        assert!(has_glyph('你') && has_glyph('a') && has_glyph('Z'));
        assert!(!has_glyph('é'));
        // 琳 is in no dictionary word (a name's character: spelled L-I-N).
        assert!(!has_glyph('琳'));
    }

    /// Every character rasterises with ink (a space without), anti-aliased (partial coverage
    /// at the edges), into its own place in the atlas.
    #[cfg(feature = "render")]
    #[test]
    fn atlas_holds_every_glyph_anti_aliased() {
        let a = Atlas::build();
        assert_eq!(a.alpha.len(), a.width * a.height);
        println!("atlas {} x {}", a.width, a.height);
        // GL_MAX_TEXTURE_SIZE of the weakest GPU targeted (VideoCore IV, the Pi builds).
        assert!(a.height <= 2048, "{}", a.height);
        let mut partial = 0usize;
        for c in all_chars() {
            let g = a.glyph(c).unwrap_or_else(|| panic!("{c:?} missing"));
            let ink: Vec<u8> = (0..g.h as usize)
                .flat_map(|r| {
                    let at = (g.y as usize + r) * a.width + g.x as usize;
                    a.alpha[at..at + g.w as usize].to_vec()
                })
                .collect();
            if c == ' ' {
                assert!(ink.iter().all(|&v| v == 0));
                continue;
            }
            assert!(
                ink.iter().filter(|&&v| v > 128).count() >= 4,
                "{c:?} has no ink"
            );
            partial += ink.iter().filter(|&&v| v > 0 && v < 255).count();
            assert!(g.advance > 0.0, "{c:?}");
        }
        assert!(
            partial > 10_000,
            "edges are not anti-aliased ({partial} partial pixels)"
        );
        assert!(a.cap_height > ATLAS_PX * 0.5 && a.cap_height < ATLAS_PX);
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
            "no glyph for {missing:?}: run runtime/src/render/fonts/subset_fonts.py"
        );
    }
}
