//! Renders an avatar file's rest pose with a tiny orthographic CPU rasteriser into a PNG
//! (front view, side view from the avatar's left, and a close-up of the face and the right hand),
//! to check by eye that the conversion gives a human facing +Z with skin-coloured hands.
//!
//! `cargo run -p signpack --example preview_avatar -- assets/avatar/mpfb2-body.srav /tmp/avatar.png`

use glam::{Quat, Vec3};
use signrt::Avatar;

struct Image {
    w: usize,
    h: usize,
    rgb: Vec<u8>,
    depth: Vec<f32>,
}

impl Image {
    fn new(w: usize, h: usize) -> Self {
        Image {
            w,
            h,
            rgb: vec![200; w * h * 3],
            depth: vec![f32::MIN; w * h],
        }
    }
}

/// Draws the mesh seen along −`view` (the camera sits on +`view`), centred on `centre`, with
/// `scale` pixels per metre, into the viewport starting at column `x0`, of size `vw`×`vh`.
#[allow(clippy::too_many_arguments)]
fn draw(
    img: &mut Image,
    avatar: &Avatar,
    positions: &[[f32; 3]],
    view: Quat,
    centre: Vec3,
    scale: f32,
    x0: usize,
    vw: usize,
) {
    let vh = img.h;
    let m = &avatar.mesh;
    let light = Vec3::new(0.3, 0.5, 1.0).normalize();
    let project = |p: Vec3| {
        let q = view * (p - centre);
        Vec3::new(
            x0 as f32 + vw as f32 / 2.0 + q.x * scale,
            vh as f32 / 2.0 - q.y * scale,
            q.z,
        )
    };
    for t in m.indices.chunks_exact(3) {
        let v = [t[0], t[1], t[2]].map(|i| i as usize);
        let p = v.map(|i| project(Vec3::from(positions[i])));
        let area = (p[1].x - p[0].x) * (p[2].y - p[0].y) - (p[2].x - p[0].x) * (p[1].y - p[0].y);
        if area >= 0.0 {
            continue; // back face (screen y points down)
        }
        let shade = v.map(|i| {
            let n = view * Vec3::from(m.normals[i]);
            let c = m.colors[i];
            let k = 0.35 + 0.65 * n.dot(light).max(0.0);
            Vec3::new(c[0] as f32, c[1] as f32, c[2] as f32) * k
        });
        let minx = p
            .iter()
            .map(|q| q.x)
            .fold(f32::MAX, f32::min)
            .floor()
            .max(x0 as f32) as usize;
        let maxx = p
            .iter()
            .map(|q| q.x)
            .fold(f32::MIN, f32::max)
            .ceil()
            .min((x0 + vw - 1) as f32) as usize;
        let miny = p
            .iter()
            .map(|q| q.y)
            .fold(f32::MAX, f32::min)
            .floor()
            .max(0.0) as usize;
        let maxy = p
            .iter()
            .map(|q| q.y)
            .fold(f32::MIN, f32::max)
            .ceil()
            .min((vh - 1) as f32) as usize;
        for y in miny..=maxy {
            for x in minx..=maxx {
                let (px, py) = (x as f32 + 0.5, y as f32 + 0.5);
                let e = |a: Vec3, b: Vec3| (b.x - a.x) * (py - a.y) - (b.y - a.y) * (px - a.x);
                let w0 = e(p[1], p[2]) / area;
                let w1 = e(p[2], p[0]) / area;
                let w2 = e(p[0], p[1]) / area;
                if w0 < 0.0 || w1 < 0.0 || w2 < 0.0 {
                    continue;
                }
                let z = w0 * p[0].z + w1 * p[1].z + w2 * p[2].z;
                let k = y * img.w + x;
                if z <= img.depth[k] {
                    continue;
                }
                img.depth[k] = z;
                let c = shade[0] * w0 + shade[1] * w1 + shade[2] * w2;
                img.rgb[k * 3..k * 3 + 3].copy_from_slice(&[c.x as u8, c.y as u8, c.z as u8]);
            }
        }
    }
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let (src, out, bend) = match args.as_slice() {
        [src, out] => (src, out, None),
        [src, out, joint, angle] => (
            src,
            out,
            Some((joint.clone(), angle.parse::<f32>().unwrap_or(0.0))),
        ),
        _ => {
            eprintln!("usage: preview_avatar AVATAR.srav OUT.png [JOINT ANGLE_RAD_ABOUT_LOCAL_X]");
            std::process::exit(2);
        }
    };
    let bytes = std::fs::read(src).expect("read avatar");
    let avatar = Avatar::decode(&bytes).expect("decode avatar");
    let mut positions = avatar.mesh.positions.clone();
    if let Some((joint, angle)) = bend {
        let s = &avatar.skeleton;
        let j = s.find(&joint).expect("joint name");
        let mut local = s.rest().to_vec();
        local[j].rotation *= Quat::from_rotation_x(angle);
        let mut world = vec![signrt::Transform::IDENTITY; s.len()];
        s.local_to_world(&local, &mut world);
        let mut pal = world.clone();
        signrt::skeleton::skinning_palette(&world, &avatar.inverse_bind, &mut pal);
        signrt::render::skin_cpu(&avatar.mesh, &pal, &mut positions);
    }
    let (vw, h) = (420, 900);
    let mut img = Image::new(vw * 4, h);
    let body = Vec3::new(0.0, 0.86, 0.0);
    let s = h as f32 / 1.9;
    draw(
        &mut img,
        &avatar,
        &positions,
        Quat::IDENTITY,
        body,
        s,
        0,
        vw,
    );
    // From the avatar's left (+X): rotate the world −90° about Y so +X faces the camera.
    draw(
        &mut img,
        &avatar,
        &positions,
        Quat::from_rotation_y(-std::f32::consts::FRAC_PI_2),
        body,
        s,
        vw,
        vw,
    );
    let head = avatar
        .skeleton
        .find("head")
        .map(|j| avatar.inverse_bind[j].inverse().translation)
        .unwrap_or(body);
    draw(
        &mut img,
        &avatar,
        &positions,
        Quat::IDENTITY,
        head + Vec3::new(0.0, 0.08, 0.0),
        1800.0,
        2 * vw,
        vw,
    );
    let hand = avatar
        .skeleton
        .find("hand_r")
        .map(|j| avatar.inverse_bind[j].inverse().translation)
        .unwrap_or(body);
    draw(
        &mut img,
        &avatar,
        &positions,
        Quat::IDENTITY,
        hand + Vec3::new(0.0, -0.07, 0.0),
        1800.0,
        3 * vw,
        vw,
    );
    let file = std::fs::File::create(out).expect("create png");
    let mut enc = png::Encoder::new(std::io::BufWriter::new(file), img.w as u32, img.h as u32);
    enc.set_color(png::ColorType::Rgb);
    enc.set_depth(png::BitDepth::Eight);
    enc.write_header()
        .expect("png header")
        .write_image_data(&img.rgb)
        .expect("png data");
}
