//! Files for looking at a gear: SVG and CSV outlines, PDB particle models.

use crate::gear::Gear;
use crate::outline::Outline;
use crate::particles::Region;
use std::fmt::Write as _;
use std::io::{self, Write};

/// An SVG drawing of `outline` with the reference, base, tip and root circles of `gear`, each labelled.
///
/// Units: the viewBox is in millimetres (1 user unit = 1 mm, width and height attributes in mm); SVG's y axis
/// points down, so y is written negated and the drawing appears as in the gear frame (tooth 0 up).
pub fn outline_svg(gear: &Gear, outline: &Outline) -> String {
    let k = 1e3;
    let (mut lo, mut hi) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
    for p in &outline.outer {
        for d in 0..2 {
            lo[d] = lo[d].min(p[d] * k);
            hi[d] = hi[d].max(p[d] * k);
        }
    }
    let margin = 0.1 * (hi[0] - lo[0]).max(hi[1] - lo[1]) + 2.0 * gear.module() * k;
    let (x0, y0) = (lo[0] - margin, -hi[1] - margin);
    let (w, h) = (hi[0] - lo[0] + 2.0 * margin, hi[1] - lo[1] + 2.0 * margin);
    let font = 0.6 * gear.module() * k;
    let stroke = 0.02 * gear.module() * k;
    let mut s = String::new();
    let _ = writeln!(s, r#"<?xml version="1.0" encoding="UTF-8"?>"#);
    let _ = writeln!(
        s,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{w:.3}mm" height="{h:.3}mm" viewBox="{x0:.4} {y0:.4} {w:.4} {h:.4}">"#
    );
    let _ = writeln!(
        s,
        "<title>Spur gear m = {} mm, z = {}, alpha = {} deg, x = {}</title>",
        gear.module() * k,
        gear.teeth(),
        gear.pressure_angle().to_degrees(),
        gear.profile_shift()
    );
    let mut path = String::new();
    let mut ring = |pts: &[[f64; 2]]| {
        for (i, p) in pts.iter().enumerate() {
            let _ = write!(
                path,
                "{}{:.6},{:.6} ",
                if i == 0 { "M" } else { "L" },
                p[0] * k,
                -p[1] * k
            );
        }
        path.push_str("Z ");
    };
    ring(&outline.outer);
    if let Some(b) = &outline.bore {
        ring(b);
    }
    let _ = writeln!(
        s,
        r##"<path d="{}" fill="#c8d2dc" fill-rule="evenodd" stroke="#203040" stroke-width="{stroke:.4}"/>"##,
        path.trim_end()
    );
    let circles = [
        ("reference", gear.reference_radius(), "#c03030", "4 2"),
        ("base", gear.base_radius(), "#3050c0", "1 1"),
        ("tip", gear.tip_radius(), "#308030", "none"),
        ("root", gear.root_radius(), "#806020", "none"),
    ];
    for (i, (name, r, colour, dash)) in circles.iter().enumerate() {
        let r = r * k;
        let dash = if *dash == "none" {
            String::new()
        } else {
            format!(r#" stroke-dasharray="{dash}""#)
        };
        let _ = writeln!(
            s,
            r#"<circle cx="0" cy="0" r="{r:.6}" fill="none" stroke="{colour}" stroke-width="{stroke:.4}"{dash}/>"#
        );
        let (tx, ty) = (hi[0] + 0.2 * margin, y0 + font * (1.5 + 1.3 * i as f64));
        let _ = writeln!(
            s,
            r#"<text x="{:.4}" y="{ty:.4}" font-family="sans-serif" font-size="{font:.4}" fill="{colour}">{name} d = {:.3} mm</text>"#,
            tx.min(x0 + w - 12.0 * font),
            2.0 * r
        );
    }
    s.push_str("</svg>\n");
    s
}

/// Writes the outer polygon of `outline` as CSV: header `x_m,y_m`, one vertex per row (metres, gear frame: centre
/// at the origin, tooth 0 on +y), counter-clockwise, closed by repeating the first vertex as the last row. The
/// bore of a whole gear (a circle of radius `outline.inner_radius`) is not written.
pub fn write_outline_csv<W: Write>(mut w: W, outline: &Outline) -> io::Result<()> {
    writeln!(w, "x_m,y_m")?;
    for p in outline.outer.iter().chain(outline.outer.first()) {
        writeln!(w, "{:e},{:e}", p[0], p[1])?;
    }
    Ok(())
}

/// [`write_outline_csv`] into a string.
pub fn outline_csv(outline: &Outline) -> String {
    let mut v = Vec::new();
    let _ = write_outline_csv(&mut v, outline);
    String::from_utf8(v).unwrap_or_default()
}

/// Element symbol written for a region, chosen for RasMol's CPK colours: Tooth O (red), Rim C (grey),
/// RimCut N (blue).
pub fn pdb_element(region: Region) -> &'static str {
    match region {
        Region::Tooth => "O",
        Region::Rim => "C",
        Region::RimCut => "N",
    }
}

/// Serial number in 5 columns: decimal up to 99999, then hybrid-36 (A0000 ... zzzzz), the convention PyMOL and
/// VMD read; beyond hybrid-36's range the numbers wrap to 1.
fn serial5(n: usize) -> String {
    const DIGITS_UPPER: &[u8] = b"0123456789ABCDEFGHIJKLMNOPQRSTUVWXYZ";
    const DIGITS_LOWER: &[u8] = b"0123456789abcdefghijklmnopqrstuvwxyz";
    let block = 26 * 36usize.pow(4);
    let n = if n > 99_999 + 2 * block {
        (n - 1) % (99_999 + 2 * block) + 1
    } else {
        n
    };
    if n <= 99_999 {
        return format!("{n:>5}");
    }
    let (mut v, digits) = if n - 100_000 < block {
        (n - 100_000 + 10 * 36usize.pow(4), DIGITS_UPPER)
    } else {
        (n - 100_000 - block + 10 * 36usize.pow(4), DIGITS_LOWER)
    };
    let mut out = [b'0'; 5];
    for slot in out.iter_mut().rev() {
        *slot = digits[v % 36];
        v /= 36;
    }
    String::from_utf8_lossy(&out).into_owned()
}

/// Writes particles as a PDB file: one HETATM record per particle in the fixed columns of the PDB format
/// (serial 7-11, name 13-16, residue 18-20, chain 22, residue number 23-26, x y z 31-54 as 8.3f, occupancy 55-60,
/// temperature factor 61-66, element 77-78), coordinates in millimetres (a REMARK says so). Residue name by region
/// (TTH, RIM, CUT), element by region ([`pdb_element`]), temperature factor 1.00 on the surface and 0.00 inside.
/// Serial numbers beyond 99999 use hybrid-36. Coordinates beyond the format's -999.999..9999.999 mm are refused
/// (`InvalidInput`).
pub fn write_pdb<W: Write>(
    mut w: W,
    title: &str,
    positions: &[[f64; 3]],
    region: &[Region],
    on_surface: &[bool],
) -> io::Result<()> {
    let clean: String = title
        .chars()
        .filter(|c| c.is_ascii() && !c.is_ascii_control())
        .take(70)
        .collect();
    writeln!(w, "{:<80}", format!("TITLE     {clean}"))?;
    writeln!(
        w,
        "{:<80}",
        "REMARK   1 COORDINATES IN MILLIMETRES (ONE PARTICLE PER RECORD)"
    )?;
    writeln!(
        w,
        "{:<80}",
        "REMARK   1 ELEMENT BY REGION: O TOOTH, C RIM, N RIM CUT; B-FACTOR 1 ON SURFACE"
    )?;
    for (i, p) in positions.iter().enumerate() {
        let mm = p.map(|v| v * 1e3);
        if mm.iter().any(|v| !(*v > -999.9995 && *v < 9999.9995)) {
            return Err(io::Error::new(
                io::ErrorKind::InvalidInput,
                format!("particle {i} at {mm:?} mm is outside the PDB coordinate range -999.999..9999.999 mm"),
            ));
        }
        let reg = region.get(i).copied().unwrap_or(Region::Rim);
        let (res, el) = match reg {
            Region::Tooth => ("TTH", pdb_element(reg)),
            Region::Rim => ("RIM", pdb_element(reg)),
            Region::RimCut => ("CUT", pdb_element(reg)),
        };
        let b = if on_surface.get(i).copied().unwrap_or(false) {
            1.0
        } else {
            0.0
        };
        writeln!(
            w,
            "HETATM{} {:<4} {:>3} A{:>4}    {:>8.3}{:>8.3}{:>8.3}{:>6.2}{:>6.2}          {:>2}  ",
            serial5(i + 1),
            format!(" {el}"),
            res,
            reg.code() + 1,
            mm[0],
            mm[1],
            mm[2],
            1.0,
            b,
            el,
        )?;
    }
    writeln!(w, "{:<80}", "END")?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hybrid_36_serials_follow_the_decimal_range() {
        assert_eq!(serial5(1), "    1");
        assert_eq!(serial5(99_999), "99999");
        assert_eq!(serial5(100_000), "A0000");
        assert_eq!(serial5(100_001), "A0001");
        assert_eq!(serial5(100_000 + 26 * 36usize.pow(4) - 1), "ZZZZZ");
        assert_eq!(serial5(100_000 + 26 * 36usize.pow(4)), "a0000");
    }
}
