//! Damage maps: a state drawn as its deformed network, intact bonds in
//! grey, bonds broken during the test in red, bonds the porosity removed
//! left out (the cavities show white), clamp rows in blue.

use crate::error::Result;
use crate::lattice::{role, BondState, Network};
use crate::output::state::Snapshot;
use std::path::Path;

/// An RGB image, row by row from the top.
#[derive(Clone, Debug, PartialEq)]
pub struct Image {
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// 3 bytes per pixel.
    pub rgb: Vec<u8>,
}

impl Image {
    fn blank(width: u32, height: u32) -> Image {
        Image {
            width,
            height,
            rgb: vec![255; (width * height * 3) as usize],
        }
    }

    /// Whether pixel (x, y) is in the image.
    fn holds(&self, (x, y): (i64, i64)) -> bool {
        x >= 0 && y >= 0 && (x as u32) < self.width && (y as u32) < self.height
    }

    fn put(&mut self, x: i64, y: i64, c: [u8; 3]) {
        if self.holds((x, y)) {
            let k = 3 * (y as usize * self.width as usize + x as usize);
            self.rgb[k..k + 3].copy_from_slice(&c);
        }
    }

    /// A line from (x0, y0) to (x1, y1) in pixels (Bresenham).
    fn line(&mut self, (x0, y0): (i64, i64), (x1, y1): (i64, i64), c: [u8; 3]) {
        let (dx, dy) = ((x1 - x0).abs(), -(y1 - y0).abs());
        let (sx, sy) = (if x0 < x1 { 1 } else { -1 }, if y0 < y1 { 1 } else { -1 });
        let (mut x, mut y, mut err) = (x0, y0, dx + dy);
        loop {
            self.put(x, y, c);
            if x == x1 && y == y1 {
                break;
            }
            let e2 = 2 * err;
            if e2 >= dy {
                err += dy;
                x += sx;
            }
            if e2 <= dx {
                err += dx;
                y += sy;
            }
        }
    }

    /// This image above `below`, with a white gap of `gap` rows (same widths).
    pub fn stacked(mut self, below: &Image, gap: u32) -> Image {
        assert_eq!(self.width, below.width, "stacked images have one width");
        self.rgb
            .extend(std::iter::repeat_n(255, (gap * self.width * 3) as usize));
        self.rgb.extend_from_slice(&below.rgb);
        self.height += gap + below.height;
        self
    }

    /// Writes the image as a PNG.
    pub fn write_png(&self, path: &Path) -> Result<()> {
        crate::plot::write_rgb(path, self.width, self.height, &self.rgb)
    }
}

const INTACT: [u8; 3] = [150, 150, 150];
const BROKEN: [u8; 3] = [220, 30, 30];
const CLAMP: [u8; 3] = [40, 70, 200];

/// The damage map of `snap`, `width` pixels wide (the height follows the
/// sample's aspect ratio; positions are drawn as they are, not magnified).
///
/// The frame holds the atoms joined by intact bonds to a clamp row (all
/// atoms where there is none): a fragment that broke free may fly off after
/// the sample fails, and framing it would shrink the sample to a corner of
/// the picture. A broken bond with an end outside the frame is not drawn (it
/// would streak across the picture to what left).
pub fn damage_map(snap: &Snapshot, width: u32) -> Image {
    let net: &Network = &snap.net;
    let s = &snap.state;
    let n = net.atoms();
    let mut uf = crate::connectivity::clusters(net);
    let clamps = [uf.find(n), uf.find(n + 1)];
    let held: Vec<bool> = (0..n).map(|i| clamps.contains(&uf.find(i))).collect();
    let none = !held.contains(&true);
    let framed = |i: &usize| none || held[*i];
    let (x0, x1, y0, y1) = (0..n).filter(framed).fold(
        (f64::INFINITY, f64::NEG_INFINITY, f64::INFINITY, f64::NEG_INFINITY),
        |(a, b, c, d), i| {
            let (x, y) = (net.ref_x[i] + s.ux[i], net.ref_y[i] + s.uy[i]);
            if x.is_finite() && y.is_finite() {
                (a.min(x), b.max(x), c.min(y), d.max(y))
            } else {
                (a, b, c, d)
            }
        },
    );
    let margin = 1.0;
    let span = (x1 - x0 + 2.0 * margin).max(1.0);
    let scale = f64::from(width.max(16)) / span;
    let height = (((y1 - y0 + 2.0 * margin).max(1.0) * scale).ceil() as u32).max(8);
    let mut img = Image::blank(width.max(16), height);
    let px = |i: usize| {
        let (x, y) = (net.ref_x[i] + s.ux[i], net.ref_y[i] + s.uy[i]);
        (
            ((x - x0 + margin) * scale).round() as i64,
            // y up, rows down.
            (f64::from(height) - (y - y0 + margin) * scale).round() as i64,
        )
    };
    // Intact bonds first, broken ones on top of them.
    for pass in [BondState::Intact, BondState::Broken] {
        for b in 0..net.slots() {
            if net.bond_state[b] != pass {
                continue;
            }
            let (i, j) = (net.bond_i[b] as usize, net.bond_j[b] as usize);
            // A bond across a periodic boundary would cross the picture.
            if (net.ref_x[j] - net.ref_x[i]).abs() > 0.5 * net.length {
                continue;
            }
            let clamp = net.flags[i] & net.flags[j] & role::FROZEN != 0;
            let c = match pass {
                BondState::Broken => BROKEN,
                _ if clamp => CLAMP,
                _ => INTACT,
            };
            let (a, b) = (px(i), px(j));
            // A broken bond of an atom that broke free (no intact path to a
            // clamp) and left its place would streak across the picture to
            // wherever the atom went: drawn only while it spans 2 spacings or less.
            let len2 = {
                let dx = net.ref_x[j] + s.ux[j] - net.ref_x[i] - s.ux[i];
                let dy = net.ref_y[j] + s.uy[j] - net.ref_y[i] - s.uy[i];
                dx * dx + dy * dy
            };
            let far = !(len2 <= 4.0);
            let freed = far && !(framed(&i) && framed(&j));
            if pass == BondState::Broken && (freed || !(img.holds(a) && img.holds(b))) {
                continue;
            }
            img.line(a, b, c);
        }
    }
    img
}

/// What the colours of a damage map mean.
pub const KEY: [([u8; 3], &str); 4] = [
    (INTACT, "intact bond"),
    (BROKEN, "broken during the test"),
    (CLAMP, "clamp rows"),
    ([255, 255, 255], "removed by the porosity (white)"),
];

/// [`damage_map`] as a figure: `title` above (the caller's: scene, seed,
/// strain), the colour key and the axes below.
pub fn damage_figure(snap: &Snapshot, width: u32, title: &str) -> Image {
    let map = damage_map(snap, width);
    let net = &snap.net;
    let notes = [format!(
        "x: along the notch and the crack, {:.0} spacings; y: across, between the clamps; deformed positions at \
         their true scale (strain {:.5})",
        net.length, snap.strain
    )];
    crate::plot::annotated(&map, title, &KEY, &notes)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::integrate::State;
    use crate::lattice::Triangular;

    #[test]
    fn broken_bonds_are_red_and_removed_ones_absent() {
        let mut net = Triangular {
            nx: 8,
            ny: 6,
            periodic_x: false,
        }
        .build(1);
        let s = State::at_rest(net.atoms());
        let snap = |net: &Network| Snapshot {
            net: net.clone(),
            state: s.clone(),
            strain: 0.0,
            progress: None,
        };
        let count = |img: &Image, c: [u8; 3]| img.rgb.chunks(3).filter(|p| *p == c).count();
        let whole = damage_map(&snap(&net), 200);
        assert_eq!(count(&whole, BROKEN), 0);
        let grey = count(&whole, INTACT);
        assert!(grey > 500, "{grey} grey pixels");
        // Break every bond of one atom, remove those of another: red
        // appears, and grey goes for both.
        let (a, b) = (2 * 6 + 3, 5 * 6 + 2);
        for k in 0..net.slots() {
            let ends = [net.bond_i[k] as usize, net.bond_j[k] as usize];
            if net.bond_state[k] == BondState::Intact && ends.contains(&a) {
                net.bond_state[k] = BondState::Broken;
            } else if net.bond_state[k] == BondState::Intact && ends.contains(&b) {
                net.bond_state[k] = BondState::Porous;
            }
        }
        let hurt = damage_map(&snap(&net), 200);
        assert!(count(&hurt, BROKEN) > 50);
        assert!(count(&hurt, INTACT) < grey - 50);
        assert_eq!((hurt.width, hurt.height), (whole.width, whole.height));
        // The freed atom flies far off: the frame stays the sample's, and its
        // broken bonds, which now reach out of the frame, are not drawn.
        let mut flown = snap(&net);
        flown.state.ux[a] += 1000.0;
        let far = damage_map(&flown, 200);
        assert_eq!((far.width, far.height), (whole.width, whole.height));
        assert_eq!(count(&far, BROKEN), 0);
        // Moved 4 spacings along x, inside the frame: its bonds span more than 2, not drawn either.
        let mut moved = snap(&net);
        moved.state.ux[a] += 4.0;
        let img = damage_map(&moved, 200);
        assert_eq!((img.width, img.height), (whole.width, whole.height));
        assert_eq!(
            count(&img, BROKEN),
            0,
            "the bonds of a freed atom that left its place are drawn"
        );
    }

    /// The figure holds the map whole, with words above it and the key below.
    #[cfg(feature = "plots")]
    #[test]
    fn a_damage_figure_has_a_title_band_the_map_and_a_key() {
        let net = Triangular {
            nx: 8,
            ny: 6,
            periodic_x: false,
        }
        .build(1);
        let snap = Snapshot {
            state: State::at_rest(net.atoms()),
            net,
            strain: 0.01,
            progress: None,
        };
        let map = damage_map(&snap, 600);
        let fig = damage_figure(&snap, 600, "a title");
        assert_eq!(fig.width, map.width);
        assert!(fig.height > map.height + 40, "{} against {}", fig.height, map.height);
        let dark = |rows: std::ops::Range<u32>| {
            rows.flat_map(|r| (0..fig.width).map(move |c| (r, c)))
                .filter(|&(r, c)| {
                    let k = 3 * (r * fig.width + c) as usize;
                    fig.rgb[k..k + 3].iter().all(|&v| v < 100)
                })
                .count()
        };
        // Text in the title band and in the key band below the map; the
        // key's swatches in the map's colours.
        assert!(dark(0..30) > 20, "no title drawn");
        let below = fig.height - 50..fig.height;
        assert!(dark(below.clone()) > 20, "no key drawn");
        let swatch = |c: [u8; 3]| {
            below
                .clone()
                .flat_map(|r| (0..fig.width).map(move |x| (r, x)))
                .any(|(r, x)| {
                    let k = 3 * (r * fig.width + x) as usize;
                    fig.rgb[k..k + 3] == c
                })
        };
        assert!(swatch(BROKEN) && swatch(CLAMP) && swatch(INTACT));
    }
}
