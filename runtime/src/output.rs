//! Headless frame writers: numbered PNG sequence, animated GIF, and YUV4MPEG2 (`.y4m`).
//! Pure Rust, no GPU. Frames are RGBA8, rows top to bottom, `width × height × 4` bytes.
//!
//! `.y4m` needs no dependency and is always built; PNG and GIF need the `export` feature.
//!
//! ## YUV4MPEG2 as written here
//! One ASCII header line, then per frame the line `FRAME` and the raw planes:
//! ```text
//! YUV4MPEG2 W<width> H<height> F<num>:<den> Ip A1:1 C<420jpeg|444> XCOLORRANGE=LIMITED\n
//! FRAME\n <Y plane: width×height bytes> <Cb plane> <Cr plane>
//! ...
//! ```
//! `Ip` = progressive, `A1:1` = square pixels. `C420jpeg` has chroma planes of
//! ⌈w/2⌉ × ⌈h/2⌉ averaged over each 2×2 block (centred siting, as JPEG/MPEG-1); `C444` has full
//! chroma planes. Colour is BT.601, limited range (Y 16–235, Cb/Cr 16–240), the range tools
//! assume for y4m. Alpha is dropped (y4m has none): render over an opaque background.
//! ffmpeg, mpv and x264 read these files directly.

use std::io::{self, Write};

#[derive(Debug, thiserror::Error)]
pub enum OutputError {
    #[error("i/o: {0}")]
    Io(#[from] io::Error),
    #[error("frame has {got} bytes, expected {want} ({width}×{height} RGBA8)")]
    FrameSize {
        got: usize,
        want: usize,
        width: u32,
        height: u32,
    },
    #[error("{width}×{height} is too large for {format} (at most {max} per side)")]
    TooLarge {
        format: &'static str,
        width: u32,
        height: u32,
        max: u32,
    },
    #[cfg(feature = "export")]
    #[error("png: {0}")]
    Png(#[from] png::EncodingError),
    #[cfg(feature = "export")]
    #[error("png: {0}")]
    PngDecode(#[from] png::DecodingError),
    #[cfg(feature = "export")]
    #[error("gif: {0}")]
    Gif(#[from] gif::EncodingError),
    #[cfg(feature = "video")]
    #[error("h264: {0}")]
    H264(#[from] openh264::Error),
    #[cfg(feature = "video")]
    #[error("mp4: {0}")]
    Mp4(#[from] mp4::Error),
    #[error("{width}×{height}: {format} needs even sides")]
    OddSize {
        format: &'static str,
        width: u32,
        height: u32,
    },
    #[error("unknown output format for {0:?}: use .mp4, .y4m, .gif or a directory for PNG frames")]
    UnknownFormat(String),
}

fn check_frame(rgba: &[u8], width: u32, height: u32) -> Result<(), OutputError> {
    let want = width as usize * height as usize * 4;
    if rgba.len() != want {
        return Err(OutputError::FrameSize {
            got: rgba.len(),
            want,
            width,
            height,
        });
    }
    Ok(())
}

/// Anything that takes a stream of RGBA8 frames.
pub trait FrameWriter {
    fn write_frame(&mut self, rgba: &[u8]) -> Result<(), OutputError>;
    /// Flush and close; returns the number of frames written.
    fn finish(self: Box<Self>) -> Result<usize, OutputError>;
}

/// Chroma layout of a y4m stream.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Chroma {
    C420jpeg,
    C444,
}

/// YUV4MPEG2 writer (see the module docs for the format).
pub struct Y4mWriter<W: Write> {
    out: W,
    width: u32,
    height: u32,
    chroma: Chroma,
    frames: usize,
    planes: Vec<u8>,
}

/// BT.601 limited range.
#[inline]
fn yuv(r: f32, g: f32, b: f32) -> (f32, f32, f32) {
    let y = 16.0 + (65.481 * r + 128.553 * g + 24.966 * b) / 255.0;
    let cb = 128.0 + (-37.797 * r - 74.203 * g + 112.0 * b) / 255.0;
    let cr = 128.0 + (112.0 * r - 93.786 * g - 18.214 * b) / 255.0;
    (y, cb, cr)
}

#[inline]
fn to_u8(v: f32) -> u8 {
    v.round().clamp(0.0, 255.0) as u8
}

impl<W: Write> Y4mWriter<W> {
    /// Write the header. `fps` is a rational `(numerator, denominator)`, e.g. `(30, 1)`.
    pub fn new(
        mut out: W,
        width: u32,
        height: u32,
        fps: (u32, u32),
        chroma: Chroma,
    ) -> Result<Self, OutputError> {
        let c = match chroma {
            Chroma::C420jpeg => "420jpeg",
            Chroma::C444 => "444",
        };
        writeln!(
            out,
            "YUV4MPEG2 W{width} H{height} F{}:{} Ip A1:1 C{c} XCOLORRANGE=LIMITED",
            fps.0,
            fps.1.max(1)
        )?;
        Ok(Y4mWriter {
            out,
            width,
            height,
            chroma,
            frames: 0,
            planes: Vec::new(),
        })
    }

    fn chroma_size(&self) -> (usize, usize) {
        match self.chroma {
            Chroma::C420jpeg => (
                (self.width as usize).div_ceil(2),
                (self.height as usize).div_ceil(2),
            ),
            Chroma::C444 => (self.width as usize, self.height as usize),
        }
    }

    pub fn write_frame(&mut self, rgba: &[u8]) -> Result<(), OutputError> {
        check_frame(rgba, self.width, self.height)?;
        let (w, h) = (self.width as usize, self.height as usize);
        let (cw, ch) = self.chroma_size();
        self.planes.resize(w * h + 2 * cw * ch, 0);
        let (yp, rest) = self.planes.split_at_mut(w * h);
        let (up, vp) = rest.split_at_mut(cw * ch);
        let px = |x: usize, y: usize| {
            let o = (y * w + x) * 4;
            (rgba[o] as f32, rgba[o + 1] as f32, rgba[o + 2] as f32)
        };
        for y in 0..h {
            for x in 0..w {
                let (r, g, b) = px(x, y);
                yp[y * w + x] = to_u8(yuv(r, g, b).0);
            }
        }
        let step = if self.chroma == Chroma::C444 { 1 } else { 2 };
        for cy in 0..ch {
            for cx in 0..cw {
                let (mut u, mut v, mut n) = (0.0, 0.0, 0.0);
                for y in cy * step..((cy + 1) * step).min(h) {
                    for x in cx * step..((cx + 1) * step).min(w) {
                        let (r, g, b) = px(x, y);
                        let (_, cb, cr) = yuv(r, g, b);
                        u += cb;
                        v += cr;
                        n += 1.0;
                    }
                }
                up[cy * cw + cx] = to_u8(u / n);
                vp[cy * cw + cx] = to_u8(v / n);
            }
        }
        self.out.write_all(b"FRAME\n")?;
        self.out.write_all(&self.planes)?;
        self.frames += 1;
        Ok(())
    }

    pub fn frames(&self) -> usize {
        self.frames
    }

    pub fn into_inner(mut self) -> Result<W, OutputError> {
        self.out.flush()?;
        Ok(self.out)
    }
}

impl<W: Write> FrameWriter for Y4mWriter<W> {
    fn write_frame(&mut self, rgba: &[u8]) -> Result<(), OutputError> {
        Y4mWriter::write_frame(self, rgba)
    }
    fn finish(self: Box<Self>) -> Result<usize, OutputError> {
        let n = self.frames;
        self.into_inner()?;
        Ok(n)
    }
}

/// Encode one RGBA8 image as PNG.
#[cfg(feature = "export")]
pub fn write_png<W: Write>(
    out: W,
    width: u32,
    height: u32,
    rgba: &[u8],
) -> Result<(), OutputError> {
    check_frame(rgba, width, height)?;
    let mut enc = png::Encoder::new(out, width, height);
    enc.set_color(png::ColorType::Rgba);
    enc.set_depth(png::BitDepth::Eight);
    let mut w = enc.write_header()?;
    w.write_image_data(rgba)?;
    w.finish()?;
    Ok(())
}

/// Decode a PNG into `(width, height, RGBA8)`, expanding grey, palette and RGB to RGBA.
#[cfg(feature = "export")]
pub fn read_png(bytes: &[u8]) -> Result<(u32, u32, Vec<u8>), OutputError> {
    let mut dec = png::Decoder::new(io::Cursor::new(bytes));
    dec.set_transformations(png::Transformations::normalize_to_color8());
    let mut reader = dec.read_info()?;
    let size = reader.output_buffer_size().ok_or(OutputError::TooLarge {
        format: "png",
        width: 0,
        height: 0,
        max: u32::MAX,
    })?;
    let mut buf = vec![0; size];
    let info = reader.next_frame(&mut buf)?;
    buf.truncate(info.buffer_size());
    let (w, h) = (info.width, info.height);
    let rgba = match info.color_type {
        png::ColorType::Rgba => buf,
        png::ColorType::Rgb => buf
            .chunks_exact(3)
            .flat_map(|c| [c[0], c[1], c[2], 255])
            .collect(),
        png::ColorType::Grayscale => buf.iter().flat_map(|&g| [g, g, g, 255]).collect(),
        png::ColorType::GrayscaleAlpha => buf
            .chunks_exact(2)
            .flat_map(|c| [c[0], c[0], c[0], c[1]])
            .collect(),
        png::ColorType::Indexed => unreachable!("EXPAND turns palettes into RGB(A)"),
    };
    Ok((w, h, rgba))
}

/// Numbered PNG files `<dir>/<prefix>00000.png`, `…00001.png`, ….
#[cfg(feature = "export")]
pub struct PngSequence {
    dir: std::path::PathBuf,
    prefix: String,
    width: u32,
    height: u32,
    frames: usize,
}

#[cfg(feature = "export")]
impl PngSequence {
    /// Creates `dir` if needed.
    pub fn new(
        dir: impl Into<std::path::PathBuf>,
        prefix: &str,
        width: u32,
        height: u32,
    ) -> Result<Self, OutputError> {
        let dir = dir.into();
        std::fs::create_dir_all(&dir)?;
        Ok(PngSequence {
            dir,
            prefix: prefix.to_string(),
            width,
            height,
            frames: 0,
        })
    }

    /// The path frame `index` is written to.
    pub fn path_of(&self, index: usize) -> std::path::PathBuf {
        self.dir.join(format!("{}{index:05}.png", self.prefix))
    }
}

#[cfg(feature = "export")]
impl FrameWriter for PngSequence {
    fn write_frame(&mut self, rgba: &[u8]) -> Result<(), OutputError> {
        let path = self.path_of(self.frames);
        let file = io::BufWriter::new(std::fs::File::create(path)?);
        write_png(file, self.width, self.height, rgba)?;
        self.frames += 1;
        Ok(())
    }
    fn finish(self: Box<Self>) -> Result<usize, OutputError> {
        Ok(self.frames)
    }
}

/// Animated GIF, looping forever, made small for sharing:
///
/// - **one shared palette** (the global colour table), 255 colours chosen by NeuQuant (gif's
///   `color_quant`) from the first frame, plus one transparent index; every frame is mapped to
///   it without dithering, so a pixel that did not change keeps its index;
/// - **frame differencing**: each later frame stores only the rectangle of pixels whose index
///   changed, with the unchanged ones inside it transparent (disposal "keep"), which LZW codes
///   in a few bits per run.
///
/// A first frame with transparent pixels (`--background transparent`) switches both off: every
/// frame then gets its own palette with alpha 0 as the transparent index, as before. GIF delays
/// are in 1/100 s, so frame rates that do not divide 100 are rounded per frame while keeping the
/// running total exact.
#[cfg(feature = "export")]
pub struct GifWriter<W: Write> {
    enc: Option<gif::Encoder<W>>,
    out: Option<W>,
    width: u32,
    height: u32,
    fps: (u32, u32),
    frames: usize,
    scratch: Vec<u8>,
    palette: Option<GifPalette>,
    /// Palette index of every pixel of the last frame written.
    previous: Vec<u8>,
    indices: Vec<u8>,
    transparent_mode: bool,
}

/// The shared palette and an exact cache of the colours already mapped. A first frame of at
/// most 255 colours is its own palette (exact); otherwise NeuQuant picks 255.
#[cfg(feature = "export")]
struct GifPalette {
    quant: Option<color_quant::NeuQuant>,
    colors: Vec<[u8; 3]>,
    cache: std::collections::HashMap<u32, u8>,
}

/// The palette index left for "unchanged" pixels.
#[cfg(feature = "export")]
const GIF_TRANSPARENT: u8 = 255;

#[cfg(feature = "export")]
impl GifPalette {
    fn new(first: &[u8]) -> GifPalette {
        let mut exact: Vec<[u8; 3]> = Vec::new();
        let mut seen = std::collections::HashSet::new();
        for px in first.chunks_exact(4) {
            if seen.insert([px[0], px[1], px[2]]) {
                exact.push([px[0], px[1], px[2]]);
                if exact.len() > 255 {
                    break;
                }
            }
        }
        if exact.len() <= 255 {
            return GifPalette {
                quant: None,
                colors: exact,
                cache: std::collections::HashMap::new(),
            };
        }
        let quant = color_quant::NeuQuant::new(10, 255, first);
        let colors = quant
            .color_map_rgb()
            .chunks_exact(3)
            .map(|c| [c[0], c[1], c[2]])
            .collect();
        GifPalette {
            quant: Some(quant),
            colors,
            cache: std::collections::HashMap::new(),
        }
    }

    /// The global colour table: the colours, padded to 256 entries (the last is the
    /// transparent one).
    fn table(&self) -> Vec<u8> {
        let mut t: Vec<u8> = self.colors.iter().flatten().copied().collect();
        t.resize(256 * 3, 0);
        t
    }

    fn index(&mut self, px: &[u8]) -> u8 {
        let key = u32::from_le_bytes([px[0], px[1], px[2], 0]);
        let (quant, colors) = (&self.quant, &self.colors);
        *self.cache.entry(key).or_insert_with(|| match quant {
            Some(q) => q.index_of(&[px[0], px[1], px[2], 255]) as u8,
            None => {
                let d = |c: &[u8; 3]| {
                    (0..3)
                        .map(|k| (c[k] as i32 - px[k] as i32).pow(2))
                        .sum::<i32>()
                };
                (0..colors.len())
                    .min_by_key(|&i| d(&colors[i]))
                    .unwrap_or(0) as u8
            }
        })
    }
}

#[cfg(feature = "export")]
impl<W: Write> GifWriter<W> {
    pub fn new(out: W, width: u32, height: u32, fps: (u32, u32)) -> Result<Self, OutputError> {
        if width > u16::MAX as u32 || height > u16::MAX as u32 {
            return Err(OutputError::TooLarge {
                format: "gif",
                width,
                height,
                max: u16::MAX as u32,
            });
        }
        Ok(GifWriter {
            enc: None,
            out: Some(out),
            width,
            height,
            fps: (fps.0.max(1), fps.1.max(1)),
            frames: 0,
            scratch: Vec::new(),
            palette: None,
            previous: Vec::new(),
            indices: Vec::new(),
            transparent_mode: false,
        })
    }

    /// Centiseconds at which frame `i` starts.
    fn start_cs(&self, i: usize) -> u64 {
        (i as u64 * 100 * self.fps.1 as u64 + self.fps.0 as u64 / 2) / self.fps.0 as u64
    }

    fn encoder(&mut self, global: &[u8]) -> Result<&mut gif::Encoder<W>, OutputError> {
        if self.enc.is_none() {
            let out = self.out.take().expect("the output before the first frame");
            let mut enc = gif::Encoder::new(out, self.width as u16, self.height as u16, global)?;
            enc.set_repeat(gif::Repeat::Infinite)?;
            self.enc = Some(enc);
        }
        Ok(self.enc.as_mut().expect("made above"))
    }

    pub fn write_frame(&mut self, rgba: &[u8]) -> Result<(), OutputError> {
        check_frame(rgba, self.width, self.height)?;
        let delay = (self.start_cs(self.frames + 1) - self.start_cs(self.frames))
            .clamp(1, u16::MAX as u64) as u16;
        let (w, h) = (self.width as usize, self.height as usize);
        if self.frames == 0 {
            self.transparent_mode = rgba.chunks_exact(4).any(|p| p[3] < 255);
        }
        if self.transparent_mode {
            self.scratch.clear();
            self.scratch.extend_from_slice(rgba);
            let mut frame = gif::Frame::from_rgba_speed(w as u16, h as u16, &mut self.scratch, 10);
            frame.delay = delay;
            frame.dispose = gif::DisposalMethod::Background;
            self.encoder(&[])?.write_frame(&frame)?;
            self.frames += 1;
            return Ok(());
        }
        if self.palette.is_none() {
            let palette = GifPalette::new(rgba);
            self.encoder(&palette.table())?;
            self.palette = Some(palette);
        }
        let pal = self.palette.as_mut().expect("made above");
        self.indices.clear();
        self.indices
            .extend(rgba.chunks_exact(4).map(|px| pal.index(px)));
        // The rectangle of changed pixels (the whole frame the first time).
        let (mut x0, mut y0, mut x1, mut y1) = (0, 0, w, h);
        if self.frames > 0 {
            (x0, y0, x1, y1) = (w, h, 0, 0);
            for y in 0..h {
                let row = y * w;
                for x in 0..w {
                    if self.indices[row + x] != self.previous[row + x] {
                        x0 = x0.min(x);
                        x1 = x1.max(x + 1);
                        y0 = y0.min(y);
                        y1 = y1.max(y + 1);
                    }
                }
            }
            if x1 <= x0 {
                // Nothing changed: one transparent pixel carries the delay.
                (x0, y0, x1, y1) = (0, 0, 1, 1);
            }
        }
        self.scratch.clear();
        for y in y0..y1 {
            for x in x0..x1 {
                let i = y * w + x;
                let keep = self.frames > 0 && self.indices[i] == self.previous[i];
                self.scratch.push(if keep {
                    GIF_TRANSPARENT
                } else {
                    self.indices[i]
                });
            }
        }
        let frame = gif::Frame {
            delay,
            dispose: gif::DisposalMethod::Keep,
            transparent: (self.frames > 0).then_some(GIF_TRANSPARENT),
            left: x0 as u16,
            top: y0 as u16,
            width: (x1 - x0) as u16,
            height: (y1 - y0) as u16,
            buffer: std::borrow::Cow::Borrowed(&self.scratch),
            ..gif::Frame::default()
        };
        self.enc
            .as_mut()
            .expect("made with the palette")
            .write_frame(&frame)?;
        std::mem::swap(&mut self.previous, &mut self.indices);
        self.frames += 1;
        Ok(())
    }

    pub fn into_inner(self) -> Result<W, OutputError> {
        match (self.enc, self.out) {
            (Some(enc), _) => Ok(enc.into_inner()?),
            (None, Some(out)) => {
                // No frame: a valid empty GIF.
                let enc = gif::Encoder::new(out, self.width as u16, self.height as u16, &[])?;
                Ok(enc.into_inner()?)
            }
            (None, None) => unreachable!("the output is either taken by the encoder or here"),
        }
    }
}

#[cfg(feature = "export")]
impl<W: Write> FrameWriter for GifWriter<W> {
    fn write_frame(&mut self, rgba: &[u8]) -> Result<(), OutputError> {
        GifWriter::write_frame(self, rgba)
    }
    fn finish(self: Box<Self>) -> Result<usize, OutputError> {
        let n = self.frames;
        let mut w = self.into_inner()?;
        w.flush()?;
        Ok(n)
    }
}

/// H.264 video in an MP4 file (`.mp4`), what phones, browsers and TVs play: Cisco's openh264
/// encoder (built from source by the `openh264` crate; Constrained Baseline profile, one
/// thread) fed BT.601 limited-range 4:2:0 frames (the same conversion as the y4m writer, and
/// the VUI says so), muxed by the `mp4` crate: one `avc1` track, SPS and PPS from the first
/// frame in its `avcC`, a key frame every [`MP4_KEY_INTERVAL_S`] seconds. Sides must be even.
#[cfg(feature = "video")]
pub struct Mp4Writer<W: Write + io::Seek> {
    encoder: openh264::encoder::Encoder,
    /// Until the first frame gives SPS and PPS (the track needs them), the file itself.
    out: Option<W>,
    mp4: Option<mp4::Mp4Writer<W>>,
    width: u32,
    height: u32,
    fps: (u32, u32),
    frames: usize,
    planes: Vec<u8>,
    sample: Vec<u8>,
}

/// Seconds between key frames of the MP4 writer (seeking in a shared clip).
#[cfg(feature = "video")]
pub const MP4_KEY_INTERVAL_S: u32 = 2;
/// Bits per second per pixel of the MP4 writer: 480×800 at 30 fps is 1.15 Mbit/s.
#[cfg(feature = "video")]
pub const MP4_BITS_PER_PIXEL_SECOND: f32 = 3.0;

#[cfg(feature = "video")]
impl<W: Write + io::Seek> Mp4Writer<W> {
    pub fn new(out: W, width: u32, height: u32, fps: (u32, u32)) -> Result<Self, OutputError> {
        use openh264::encoder::{
            BitRate, EncoderConfig, FrameRate, IntraFramePeriod, Profile, RateControlMode,
            UsageType, VuiConfig,
        };
        if width % 2 == 1 || height % 2 == 1 {
            return Err(OutputError::OddSize {
                format: "mp4",
                width,
                height,
            });
        }
        if width > 4096 || height > 4096 {
            return Err(OutputError::TooLarge {
                format: "mp4",
                width,
                height,
                max: 4096,
            });
        }
        let fps = (fps.0.max(1), fps.1.max(1));
        let rate = fps.0 as f32 / fps.1 as f32;
        let bps =
            (width * height) as f32 * MP4_BITS_PER_PIXEL_SECOND * rate.min(30.0) / 30.0 * 30.0;
        let config = EncoderConfig::new()
            .usage_type(UsageType::CameraVideoRealTime)
            .profile(Profile::Baseline)
            .rate_control_mode(RateControlMode::Quality)
            .bitrate(BitRate::from_bps(bps as u32))
            .max_frame_rate(FrameRate::from_hz(rate))
            .intra_frame_period(IntraFramePeriod::from_num_frames(
                (rate * MP4_KEY_INTERVAL_S as f32).round().max(1.0) as u32,
            ))
            .skip_frames(false)
            .num_threads(1)
            .vui(VuiConfig::bt601());
        let encoder = openh264::encoder::Encoder::with_api_config(
            openh264::OpenH264API::from_source(),
            config,
        )?;
        Ok(Mp4Writer {
            encoder,
            out: Some(out),
            mp4: None,
            width,
            height,
            fps,
            frames: 0,
            planes: Vec::new(),
            sample: Vec::new(),
        })
    }

    pub fn write_frame(&mut self, rgba: &[u8]) -> Result<(), OutputError> {
        check_frame(rgba, self.width, self.height)?;
        let (w, h) = (self.width as usize, self.height as usize);
        rgba_to_i420(rgba, w, h, &mut self.planes);
        let (y, uv) = self.planes.split_at(w * h);
        let (u, v) = uv.split_at(w * h / 4);
        let yuv = openh264::formats::YUVSlices::new((y, u, v), (w, h), (w, w / 2, w / 2));
        let bits = self.encoder.encode(&yuv)?;
        // Annex B NAL units → the sample's length-prefixed ones; SPS (7) and PPS (8) go to the
        // track's avcC instead.
        let (mut sps, mut pps) = (None, None);
        let mut key = false;
        self.sample.clear();
        for l in 0..bits.num_layers() {
            let Some(layer) = bits.layer(l) else { continue };
            for n in 0..layer.nal_count() {
                let Some(nal) = layer.nal_unit(n) else {
                    continue;
                };
                let body = strip_start_code(nal);
                let Some(&head) = body.first() else { continue };
                match head & 0x1f {
                    7 => sps = Some(body.to_vec()),
                    8 => pps = Some(body.to_vec()),
                    t => {
                        key |= t == 5;
                        self.sample
                            .extend_from_slice(&(body.len() as u32).to_be_bytes());
                        self.sample.extend_from_slice(body);
                    }
                }
            }
        }
        if self.mp4.is_none() {
            let (Some(sps), Some(pps)) = (sps, pps) else {
                return Err(OutputError::H264(openh264::Error::msg(
                    "the first frame came without SPS and PPS",
                )));
            };
            let out = self.out.take().expect("the file before the first frame");
            let config = mp4::Mp4Config {
                major_brand: "isom".parse().expect("four letters"),
                minor_version: 512,
                compatible_brands: ["isom", "iso2", "avc1", "mp41"]
                    .iter()
                    .map(|b| b.parse().expect("four letters"))
                    .collect(),
                timescale: 1000,
            };
            let mut mp4 = mp4::Mp4Writer::write_start(out, &config)?;
            mp4.add_track(&mp4::TrackConfig {
                track_type: mp4::TrackType::Video,
                timescale: self.fps.0,
                language: "und".into(),
                media_conf: mp4::MediaConfig::AvcConfig(mp4::AvcConfig {
                    width: w as u16,
                    height: h as u16,
                    seq_param_set: sps,
                    pic_param_set: pps,
                }),
            })?;
            self.mp4 = Some(mp4);
        }
        if !self.sample.is_empty() {
            let mp4 = self.mp4.as_mut().expect("made above");
            mp4.write_sample(
                1,
                &mp4::Mp4Sample {
                    start_time: self.frames as u64 * self.fps.1 as u64,
                    duration: self.fps.1,
                    rendering_offset: 0,
                    is_sync: key,
                    bytes: bytes::Bytes::copy_from_slice(&self.sample),
                },
            )?;
        }
        self.frames += 1;
        Ok(())
    }

    pub fn into_inner(self) -> Result<W, OutputError> {
        match (self.mp4, self.out) {
            (Some(mut mp4), _) => {
                mp4.write_end()?;
                Ok(mp4.into_writer())
            }
            (None, Some(out)) => Ok(out),
            (None, None) => unreachable!("the file is either in the muxer or here"),
        }
    }
}

#[cfg(feature = "video")]
impl<W: Write + io::Seek> FrameWriter for Mp4Writer<W> {
    fn write_frame(&mut self, rgba: &[u8]) -> Result<(), OutputError> {
        Mp4Writer::write_frame(self, rgba)
    }
    fn finish(self: Box<Self>) -> Result<usize, OutputError> {
        let n = self.frames;
        let mut w = self.into_inner()?;
        w.flush()?;
        Ok(n)
    }
}

#[cfg(feature = "video")]
fn strip_start_code(nal: &[u8]) -> &[u8] {
    if nal.starts_with(&[0, 0, 0, 1]) {
        &nal[4..]
    } else if nal.starts_with(&[0, 0, 1]) {
        &nal[3..]
    } else {
        nal
    }
}

/// RGBA8 (even sides) → I420 planes (Y, then U and V at half size), BT.601 limited range,
/// chroma averaged over each 2×2 block, as the y4m writer's `C420jpeg`.
pub fn rgba_to_i420(rgba: &[u8], w: usize, h: usize, out: &mut Vec<u8>) {
    let (cw, ch) = (w / 2, h / 2);
    out.resize(w * h + 2 * cw * ch, 0);
    let (yp, rest) = out.split_at_mut(w * h);
    let (up, vp) = rest.split_at_mut(cw * ch);
    let px = |x: usize, y: usize| {
        let o = (y * w + x) * 4;
        (rgba[o] as f32, rgba[o + 1] as f32, rgba[o + 2] as f32)
    };
    for y in 0..h {
        for x in 0..w {
            let (r, g, b) = px(x, y);
            yp[y * w + x] = to_u8(yuv(r, g, b).0);
        }
    }
    for cy in 0..ch {
        for cx in 0..cw {
            let (mut u, mut v) = (0.0, 0.0);
            for (x, y) in [(0, 0), (1, 0), (0, 1), (1, 1)] {
                let (r, g, b) = px(cx * 2 + x, cy * 2 + y);
                let (_, cb, cr) = yuv(r, g, b);
                u += cb;
                v += cr;
            }
            up[cy * cw + cx] = to_u8(u / 4.0);
            vp[cy * cw + cx] = to_u8(v / 4.0);
        }
    }
}

/// Pick a writer by the path: `*.mp4` (H.264), `*.y4m` (4:2:0), `*.gif`, anything else a
/// directory of PNGs.
pub fn open(
    path: &std::path::Path,
    width: u32,
    height: u32,
    fps: (u32, u32),
) -> Result<Box<dyn FrameWriter>, OutputError> {
    let ext = path
        .extension()
        .and_then(|e| e.to_str())
        .map(|e| e.to_ascii_lowercase());
    let file = || -> Result<io::BufWriter<std::fs::File>, OutputError> {
        Ok(io::BufWriter::new(std::fs::File::create(path)?))
    };
    match ext.as_deref() {
        Some("y4m") => Ok(Box::new(Y4mWriter::new(
            file()?,
            width,
            height,
            fps,
            Chroma::C420jpeg,
        )?)),
        #[cfg(feature = "export")]
        Some("gif") => Ok(Box::new(GifWriter::new(file()?, width, height, fps)?)),
        #[cfg(feature = "video")]
        Some("mp4") => Ok(Box::new(Mp4Writer::new(file()?, width, height, fps)?)),
        #[cfg(feature = "export")]
        None => Ok(Box::new(PngSequence::new(path, "frame", width, height)?)),
        _ => Err(OutputError::UnknownFormat(path.display().to_string())),
    }
}

/// Count the frames of a y4m stream and return its header line (for tests and checks).
pub fn y4m_frames(bytes: &[u8]) -> Option<(String, usize)> {
    let nl = bytes.iter().position(|&b| b == b'\n')?;
    let header = std::str::from_utf8(&bytes[..nl]).ok()?.to_string();
    let mut it = header.split(' ');
    if it.next()? != "YUV4MPEG2" {
        return None;
    }
    let (mut w, mut h, mut c) = (0usize, 0usize, "420jpeg");
    for tok in it {
        match tok.as_bytes().first() {
            Some(b'W') => w = tok[1..].parse().ok()?,
            Some(b'H') => h = tok[1..].parse().ok()?,
            Some(b'C') => c = &tok[1..],
            _ => {}
        }
    }
    let frame = w * h
        + 2 * match c {
            "444" => w * h,
            _ => w.div_ceil(2) * h.div_ceil(2),
        };
    let mut at = nl + 1;
    let mut n = 0;
    while at < bytes.len() {
        let line_end = at + bytes[at..].iter().position(|&b| b == b'\n')?;
        if !bytes[at..line_end].starts_with(b"FRAME") {
            return None;
        }
        at = line_end + 1 + frame;
        if at > bytes.len() {
            return None;
        }
        n += 1;
    }
    Some((header, n))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Frames of a moving square (few colours, so the shared palette is exact), written with
    /// frame differencing and decoded by compositing each frame over the last: every frame
    /// comes back pixel for pixel, and the later frames store only the changed rectangle.
    #[cfg(feature = "export")]
    #[test]
    fn gif_frame_differencing_round_trips() {
        let (w, h) = (40u32, 30u32);
        let frame = |k: u32| -> Vec<u8> {
            (0..w * h)
                .flat_map(|i| {
                    let (x, y) = (i % w, i / w);
                    if (k..k + 8).contains(&x) && (10..18).contains(&y) {
                        [200, 60, 40, 255]
                    } else if y >= 26 {
                        [0, 0, 0, 255]
                    } else {
                        [220, 224, 230, 255]
                    }
                })
                .collect()
        };
        let mut g = GifWriter::new(Vec::new(), w, h, (10, 1)).unwrap();
        for k in 0..6 {
            g.write_frame(&frame(k * 3)).unwrap();
        }
        let bytes = g.into_inner().unwrap();
        let mut opts = gif::DecodeOptions::new();
        opts.set_color_output(gif::ColorOutput::RGBA);
        let mut dec = opts.read_info(std::io::Cursor::new(&bytes)).unwrap();
        let mut canvas = vec![0u8; (w * h * 4) as usize];
        let mut k = 0;
        while let Some(f) = dec.read_next_frame().unwrap() {
            if k > 0 {
                assert!(
                    f.width < w as u16 && f.height <= 11,
                    "frame {k}: {}×{}",
                    f.width,
                    f.height
                );
            }
            for y in 0..f.height as usize {
                for x in 0..f.width as usize {
                    let s = (y * f.width as usize + x) * 4;
                    if f.buffer[s + 3] == 0 {
                        continue;
                    }
                    let d = ((f.top as usize + y) * w as usize + f.left as usize + x) * 4;
                    canvas[d..d + 4].copy_from_slice(&f.buffer[s..s + 4]);
                }
            }
            let want = frame(k * 3);
            let off = canvas
                .chunks_exact(4)
                .zip(want.chunks_exact(4))
                .filter(|(a, b)| a != b)
                .count();
            assert_eq!(off, 0, "frame {k}: {off} pixels differ");
            k += 1;
        }
        assert_eq!(k, 6);
    }

    fn frame(w: u32, h: u32, k: u8) -> Vec<u8> {
        (0..w * h)
            .flat_map(|i| [(i as u8).wrapping_mul(7), k.wrapping_mul(40), 200 - k, 255])
            .collect()
    }

    #[test]
    fn y4m_has_header_and_frame_count() {
        for (chroma, name) in [(Chroma::C420jpeg, "C420jpeg"), (Chroma::C444, "C444")] {
            let mut w = Y4mWriter::new(Vec::new(), 7, 5, (30, 1), chroma).unwrap();
            for k in 0..4 {
                w.write_frame(&frame(7, 5, k)).unwrap();
            }
            assert!(w.write_frame(&[0; 3]).is_err());
            let bytes = w.into_inner().unwrap();
            let (header, n) = y4m_frames(&bytes).unwrap();
            assert_eq!(
                header,
                format!("YUV4MPEG2 W7 H5 F30:1 Ip A1:1 {name} XCOLORRANGE=LIMITED")
            );
            assert_eq!(n, 4);
            let plane = if chroma == Chroma::C444 { 35 } else { 4 * 3 };
            assert_eq!(bytes.len(), header.len() + 1 + 4 * (6 + 35 + 2 * plane));
        }
    }

    #[test]
    fn y4m_colours_are_bt601_limited() {
        let mut w = Y4mWriter::new(Vec::new(), 2, 2, (25, 1), Chroma::C420jpeg).unwrap();
        let white: Vec<u8> = [255, 255, 255, 255].repeat(4);
        w.write_frame(&white).unwrap();
        let b = w.into_inner().unwrap();
        let data = &b[b.len() - 6..];
        assert_eq!(data, &[235, 235, 235, 235, 128, 128]);
    }

    #[cfg(feature = "export")]
    #[test]
    fn png_round_trips() {
        let img = frame(9, 4, 3);
        let mut bytes = Vec::new();
        write_png(&mut bytes, 9, 4, &img).unwrap();
        let (w, h, back) = read_png(&bytes).unwrap();
        assert_eq!((w, h), (9, 4));
        assert_eq!(back, img);
    }

    #[cfg(feature = "export")]
    #[test]
    fn gif_decodes_to_n_frames() {
        let mut g = GifWriter::new(Vec::new(), 16, 8, (30, 1)).unwrap();
        for k in 0..5 {
            g.write_frame(&frame(16, 8, k)).unwrap();
        }
        let bytes = g.into_inner().unwrap();
        let mut opts = gif::DecodeOptions::new();
        opts.set_color_output(gif::ColorOutput::RGBA);
        let mut dec = opts.read_info(std::io::Cursor::new(bytes)).unwrap();
        let mut n = 0;
        let mut delays = 0u32;
        while let Some(f) = dec.read_next_frame().unwrap() {
            // The first frame whole, the others only where they changed.
            assert!(f.left + f.width <= 16 && f.top + f.height <= 8);
            if n == 0 {
                assert_eq!((f.width, f.height), (16, 8));
            }
            delays += f.delay as u32;
            n += 1;
        }
        assert_eq!(n, 5);
        // 5 frames at 30 fps = 16.7 cs, rounded per frame but exact in total.
        assert_eq!(delays, 17);
    }

    #[cfg(feature = "export")]
    #[test]
    fn png_sequence_numbers_files() {
        let dir = std::env::temp_dir().join(format!("signrt-pngseq-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        let mut w = open(&dir, 4, 4, (30, 1)).unwrap();
        for k in 0..3 {
            w.write_frame(&frame(4, 4, k)).unwrap();
        }
        assert_eq!(w.finish().unwrap(), 3);
        for i in 0..3 {
            assert!(dir.join(format!("frame{i:05}.png")).is_file());
        }
        assert!(!dir.join("frame00003.png").exists());
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
