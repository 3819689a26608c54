#!/usr/bin/env python3
"""Finite-element reference for the single-tooth-pair mesh stiffness of spur gears.

What it computes
----------------
For each gear pair, the single-pair stiffness at the working pitch point

    k = F_n / (u_1 + u_2)        [N/(mm um) per mm of face width]

where u_i is the displacement, along the load direction (inward flank normal,
i.e. the line of action), of the flank point at the centre of the contact
pressure of gear i, with the gear's bore held.  Plane strain, linear elastic
steel (E = 206 GPa, nu = 0.3).

How
---
* Geometry: the exact closed outline of the whole gear (all teeth) exported by
  ``gearsph gear ... --export g.csv``; the body is the region between that outline
  and a bore circle of radius 0.3 * m z / 2.  The loaded flank (right flank of
  tooth 0, centred on the +y axis) is replaced near the pitch point by points
  sampled on the exact involute, graded down to the contact element size, with
  vertices exactly at the contact point and at s = +-a.
* Mesh: ``triangle`` (constrained Delaunay, quality 30 deg), refined with a
  per-triangle area constraint from a size field
      h(d) = min(h_far, h_c + g * max(0, d - a))   (d: distance to the contact)
  capped at m/20 within 2.5 m of the contact (loaded tooth and its fillets),
  h_far = m/4.  Far teeth are resampled from the outline at spacing h.
* Elements: P2 (quadratic) triangles, ``scikit-fem``, plane-strain Lame
  parameters; direct sparse solve (SuperLU).
* Load: Hertz line-contact pressure p(s) = p0 sqrt(1 - s^2/a^2) on the flank,
  s = arc length from the contact point (exact involute arc length
  s(r) = (r^2 - r_b^2) / (2 r_b)), acting along the inward facet normal;
  a = sqrt(4 F_n R / (pi E*)), 1/R = 1/rho_1 + 1/rho_2, rho_i = r_b,i tan(alpha_w),
  E* = E / (2 (1 - nu^2)), p0 = 2 F_n / (pi a); F_n = 200e3 / cos(alpha_w) N/m.
  The discrete load is scaled so that its integral is exactly F_n.
* Convergence: k at contact element sizes a/10, a/20, a/40.
* Flattening check (pair 1, driver): Delta(d) = u(contact) - u(depth d along the
  inward normal), compared with the half-plane formula
  Delta_hp(d) = (2F/(pi E'))[ln((d+sqrt(d^2+a^2))/a) - nu'(d sqrt(d^2+a^2)-d^2)/a^2].

How to run
----------
    python3 -m venv /path/to/venv
    /path/to/venv/bin/pip install numpy==2.4.6 scipy==1.17.1 scikit-fem==12.0.2 triangle==20250106
    /path/to/venv/bin/python scripts/fe_mesh_stiffness.py [--gearsph PATH] [--fast]

``--gearsph`` (or env var GEARSPH) is the gearsph binary (default: ``gearsph`` on PATH).
``--fast`` runs only the a/10 and a/20 meshes; ``--global-check`` adds pair 1 at
a/20 with the tooth and body element sizes halved (about 1.5 M dofs, ~9 GB RAM).
Single-threaded it takes about 4 minutes (plus ~5 for the global check).
"""

import argparse
import json
import os
import subprocess
import sys
import tempfile
import time

import numpy as np
import scipy.sparse.linalg as spla
import triangle
import skfem
from skfem import (Basis, ElementTriP2, ElementVector, FacetBasis, LinearForm,
                   MeshTri, asm)
from skfem.helpers import dot
from skfem.models.elasticity import lame_parameters, linear_elasticity

E_MOD = 206e9
NU = 0.3
W_TANGENTIAL = 200e3          # N/m, tangential load at the reference circle
BORE_FRACTION = 0.3           # bore radius / reference radius

PAIRS = {
    "pair 1 (m4, z21/42, x0/0, 20deg)": dict(module=4e-3, teeth=(21, 42), shift=(0.0, 0.0), alpha_deg=20.0),
    "pair 2 (m3, z19/31, x+0.25/-0.1, 22.5deg)": dict(module=3e-3, teeth=(19, 31), shift=(0.25, -0.1), alpha_deg=22.5),
}


# ---------------------------------------------------------------- gearsph I/O
def run_gearsph(exe, args):
    out = subprocess.run([exe] + args, check=True, capture_output=True, text=True)
    return out.stdout


def common_args(module, teeth, shift, alpha_deg):
    return ["--module", repr(module), "--teeth", str(teeth), "--profile-shift", repr(shift),
            "--pressure-angle-deg", repr(alpha_deg)]


def gear_data(exe, module, teeth, shift, alpha_deg):
    """Radii (JSON) and the closed outline (N x 2 array, last point = first)."""
    data = json.loads(run_gearsph(exe, ["gear"] + common_args(module, teeth, shift, alpha_deg) + ["--json"]))
    with tempfile.TemporaryDirectory() as tmp:
        path = os.path.join(tmp, "g.csv")
        run_gearsph(exe, ["gear"] + common_args(module, teeth, shift, alpha_deg) + ["--export", path])
        outline = np.loadtxt(path, delimiter=",", skiprows=1)
    return data, outline


def pair_data(exe, module, teeth, shift, alpha_deg):
    args = ["pair", "--module", repr(module), "--teeth", str(teeth[0]), str(teeth[1]),
            "--profile-shift", repr(shift[0]), repr(shift[1]), "--pressure-angle-deg", repr(alpha_deg), "--json"]
    return json.loads(run_gearsph(exe, args))


# ---------------------------------------------------------------- involute flank
def inv(alpha):
    return np.tan(alpha) - alpha


class Flank:
    """Right flank (x > 0 side) of tooth 0, the tooth centred on the +y axis."""

    def __init__(self, gear):
        self.rb = gear["base_radius_m"]
        self.r_ref = gear["reference_radius_m"]
        alpha0 = np.radians(gear["pressure_angle_deg"])
        # half tooth angle at the base circle
        self.psi_b = gear["tooth_thickness_reference_m"] / (2 * self.r_ref) + inv(alpha0)

    def s_of_r(self, r):
        """Involute arc length from the base circle."""
        return (r ** 2 - self.rb ** 2) / (2 * self.rb)

    def r_of_s(self, s):
        return np.sqrt(self.rb ** 2 + 2 * self.rb * s)

    def point(self, r):
        r = np.asarray(r, float)
        alpha_r = np.arccos(self.rb / r)
        theta = np.pi / 2 - (self.psi_b - inv(alpha_r))
        return np.stack([r * np.cos(theta), r * np.sin(theta)], axis=-1)

    def inward_normal(self, r):
        """Unit inward normal at radius r: the outward normal of the right flank
        points away from the tooth (to -theta side), so inward is its negative."""
        eps = 1e-7 * r
        t = self.point(r + eps) - self.point(r - eps)     # tangent, outwards in r
        t /= np.linalg.norm(t)
        # right flank, traversing outwards in r: the tooth interior is on the left
        return np.array([-t[1], t[0]])


# ---------------------------------------------------------------- geometry + mesh
class SizeField:
    """Element size: h_c within a of the contact, growing linearly (slope g),
    at most m/20 (x global) near the loaded tooth, m/4 (x global) elsewhere."""

    def __init__(self, contact, a, h_c, module, grading=0.2, global_factor=1.0):
        self.c, self.a, self.h_c, self.m, self.g = contact, a, h_c, module, grading
        self.h_far, self.h_tooth = global_factor * module / 4, global_factor * module / 20

    def __call__(self, x):
        d = np.linalg.norm(np.atleast_2d(x) - self.c, axis=1)
        h = np.minimum(self.h_far, self.h_c + self.g * np.maximum(0.0, d - self.a))
        return np.where(d < 2.5 * self.m, np.minimum(h, self.h_tooth), h)


def flank_samples(flank, r_w, a, size, r_lo, r_hi):
    """Radii on the involute between r_lo and r_hi: uniform spacing <= h_c under
    the pressure (vertices exactly at s = 0 and s = +-a), then graded by the
    size field out to the ends."""
    s_c = flank.s_of_r(r_w)
    n_in = int(np.ceil(a / size.h_c))
    s_list = list(s_c + np.linspace(-a, a, 2 * n_in + 1))
    for direction, s_end in ((+1, flank.s_of_r(r_hi)), (-1, flank.s_of_r(r_lo))):
        s = s_c + direction * a
        while True:
            s = s + direction * size(flank.point(flank.r_of_s(s)))[0]
            if direction * (s_end - s) <= 0:
                break
            s_list.append(s)
    return flank.r_of_s(np.sort(np.array(s_list)))


def build_outline(outline, flank, r_w, a, size):
    """Outline polygon (open, CCW) with the loaded flank replaced by dense
    involute samples near the pitch point and far teeth resampled coarser.
    Returns the vertices and the index of the contact vertex."""
    pts = outline[:-1] if np.allclose(outline[0], outline[-1]) else outline
    r = np.hypot(pts[:, 0], pts[:, 1])
    theta = np.arctan2(pts[:, 1], pts[:, 0])
    m = size.m
    r_lo, r_hi = r_w - 0.25 * m, r_w + 0.25 * m
    # right flank of tooth 0: just right of the +y axis, within about one module
    on_flank = (r > r_lo) & (r < r_hi) & (theta < np.pi / 2) & (theta > np.pi / 2 - m / r_w)
    idx = np.where(on_flank)[0]
    assert len(idx) > 2 and np.all(np.diff(idx) == 1), "loaded flank not contiguous in the outline"
    # check the outline lies on our involute there (sanity of the flank model)
    err = np.max(np.linalg.norm(pts[idx] - flank.point(r[idx]), axis=1))
    assert err < 1e-7, f"outline deviates from the involute by {err:.2e} m"
    radii = flank_samples(flank, r_w, a, size, r_lo, r_hi)
    if r[idx[0]] > r[idx[-1]]:      # outline runs down the flank here
        radii = radii[::-1]
    new_flank = flank.point(radii)
    contact_local = int(np.argmin(np.abs(radii - r_w)))
    before, after = pts[:idx[0]], pts[idx[-1] + 1:]
    before, after = resample(before, size), resample(after, size)
    verts = np.vstack([before, new_flank, after])
    return verts, len(before) + contact_local


def resample(poly, size):
    """Drop outline vertices closer than ~the local element size (open polyline,
    endpoints kept) so far teeth do not force tiny elements."""
    if len(poly) < 3:
        return poly
    h = size(poly)
    keep = [0]
    acc = 0.0
    seg = np.linalg.norm(np.diff(poly, axis=0), axis=1)
    for i in range(1, len(poly) - 1):
        acc += seg[i - 1]
        if acc >= 0.7 * h[i]:
            keep.append(i)
            acc = 0.0
    keep.append(len(poly) - 1)
    return poly[keep]


def mesh_gear(verts, bore_r, size, h_bore):
    n_out = len(verts)
    n_b = max(64, int(np.ceil(2 * np.pi * bore_r / h_bore)))
    phi = np.linspace(0, 2 * np.pi, n_b, endpoint=False)
    bore = bore_r * np.stack([np.cos(phi), np.sin(phi)], axis=1)
    seg_out = np.stack([np.arange(n_out), (np.arange(n_out) + 1) % n_out], axis=1)
    seg_b = n_out + np.stack([np.arange(n_b), (np.arange(n_b) + 1) % n_b], axis=1)
    geom = dict(vertices=np.vstack([verts, bore]), segments=np.vstack([seg_out, seg_b]),
                holes=np.array([[0.0, 0.0]]))
    tri = triangle.triangulate(geom, "pq30")
    for _ in range(30):
        p, t = tri["vertices"], tri["triangles"]
        # the smallest size over the corners and the centroid of each triangle
        h = np.minimum.reduce([size(p[t[:, k]]) for k in range(3)] + [size(p[t].mean(axis=1))])
        target = np.sqrt(3) / 4 * h ** 2
        x, y = p[t].transpose(2, 0, 1)
        area = 0.5 * np.abs((x[:, 1] - x[:, 0]) * (y[:, 2] - y[:, 0]) - (x[:, 2] - x[:, 0]) * (y[:, 1] - y[:, 0]))
        if np.all(area <= 1.5 * target):
            break
        tri = triangle.triangulate(dict(vertices=p, triangles=t, segments=tri["segments"],
                                        triangle_max_area=np.maximum(target, 1e-30)), "rpq30a")
    # the first n_out input vertices keep their indices in triangle's output
    return tri["vertices"], tri["triangles"], n_b


# ---------------------------------------------------------------- FE solve
def solve_gear(p, t, flank, r_w, a, f_n, bore_r, contact_vertex, probes=()):
    mesh = MeshTri(p.T.copy(), t.T.copy())
    basis = Basis(mesh, ElementVector(ElementTriP2()), intorder=4)
    lam, mu = lame_parameters(E_MOD, NU)            # 3-D Lame values = plane strain
    K = asm(linear_elasticity(lam, mu), basis)

    c = p[contact_vertex]
    s_c = flank.s_of_r(r_w)
    mid = mesh.p[:, mesh.facets[:, mesh.boundary_facets()]].mean(axis=1).T
    s_mid = flank.s_of_r(np.hypot(mid[:, 0], mid[:, 1])) - s_c
    loaded = mesh.boundary_facets()[(np.abs(s_mid) < a) & (np.linalg.norm(mid - c, axis=1) < 2 * a)]
    fb = FacetBasis(mesh, basis.elem, facets=loaded, intorder=12)

    def pressure(x):
        s = flank.s_of_r(np.sqrt(x[0] ** 2 + x[1] ** 2)) - s_c
        return np.sqrt(np.clip(1 - (s / a) ** 2, 0, None))

    @LinearForm
    def traction(v, w):
        return -pressure(w.x) * dot(w.n, v)          # pressure pushes along -n (inward)

    @skfem.Functional
    def total(w):
        return pressure(w.x)

    f = asm(traction, fb)
    shape_integral = asm(total, FacetBasis(mesh, ElementTriP2(), facets=loaded, intorder=12))
    f *= f_n / shape_integral                        # exact total F_n

    # bore facets: boundary facets well inside the root circle
    bf = mesh.boundary_facets()
    bore_facets = bf[np.hypot(*mesh.p[:, mesh.facets[:, bf]].mean(axis=1)) < 1.01 * bore_r]
    fixed = basis.get_dofs(facets=bore_facets).all()
    u = np.zeros(basis.N)
    free = np.setdiff1d(np.arange(basis.N), fixed)
    u[free] = spla.spsolve(K[free][:, free].tocsc(), f[free])

    n_in = flank.inward_normal(r_w)
    dofs = basis.nodal_dofs[:, contact_vertex]
    u_c = float(u[dofs] @ n_in)
    u_probe = []
    if len(probes):
        # probes of a vector basis: all x-components, then all y-components
        up = (basis.probes(np.asarray(probes).T) @ u).reshape(2, -1)
        u_probe = list(up.T @ n_in)
    return dict(u=u_c, nel=mesh.t.shape[1], nnodes=basis.N // 2, ndof=basis.N,
                u_probe=u_probe, contact=c, n_in=n_in)


# ---------------------------------------------------------------- pair set-up
def pair_setup(exe, spec):
    pr = pair_data(exe, spec["module"], spec["teeth"], spec["shift"], spec["alpha_deg"])
    alpha_w = np.radians(pr["working_pressure_angle_deg"])
    f_n = W_TANGENTIAL / np.cos(alpha_w)
    rb = [pr["driver"]["base_radius_m"], pr["driven"]["base_radius_m"]]
    rho = [r * np.tan(alpha_w) for r in rb]
    R = 1 / (1 / rho[0] + 1 / rho[1])
    e_star = E_MOD / (2 * (1 - NU ** 2))
    a = np.sqrt(4 * f_n * R / (np.pi * e_star))
    return pr, alpha_w, f_n, a


def half_plane_delta(d, f_n, a):
    e_p = E_MOD / (1 - NU ** 2)
    nu_p = NU / (1 - NU)
    q = np.sqrt(d ** 2 + a ** 2)
    return 2 * f_n / (np.pi * e_p) * (np.log((d + q) / a) - nu_p * (d * q - d ** 2) / a ** 2)


def compute_gear(exe, spec, i, alpha_w, f_n, a, h_c, probe_depths=(), global_factor=1.0):
    module, z, x = spec["module"], spec["teeth"][i], spec["shift"][i]
    gear, outline = gear_data(exe, module, z, x, spec["alpha_deg"])
    flank = Flank(gear)
    r_w = flank.rb / np.cos(alpha_w)
    contact = flank.point(r_w)
    size = SizeField(contact, a, h_c, module, global_factor=global_factor)
    verts, cv = build_outline(outline, flank, r_w, a, size)
    bore_r = BORE_FRACTION * gear["reference_radius_m"]
    p, t, _ = mesh_gear(verts, bore_r, size, h_bore=size.h_far)
    assert np.allclose(p[cv], contact, atol=1e-12)
    n_in = flank.inward_normal(r_w)
    probes = []
    depth_list = list(probe_depths)
    if depth_list:
        # depth where the normal crosses the tooth centreline (x = 0)
        h_centre = -contact[0] / n_in[0]
        depth_list = depth_list + [h_centre]
        probes = [contact + d * n_in for d in depth_list]
    res = solve_gear(p, t, flank, r_w, a, f_n, bore_r, cv, probes)
    res["depths"] = depth_list
    res["r_w"] = r_w
    return res


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--gearsph", default=os.environ.get("GEARSPH", "gearsph"))
    ap.add_argument("--fast", action="store_true", help="only a/10 and a/20")
    ap.add_argument("--global-check", action="store_true",
                    help="also pair 1 at a/20 with the far and tooth sizes halved")
    args = ap.parse_args()
    divisors = (10, 20) if args.fast else (10, 20, 40)

    print(f"numpy {np.__version__}, scipy {__import__('scipy').__version__}, "
          f"scikit-fem {skfem.__version__ if hasattr(skfem, '__version__') else '?'}")
    for name, spec in PAIRS.items():
        pr, alpha_w, f_n, a = pair_setup(args.gearsph, spec)
        print(f"\n## {name}")
        print(f"alpha_w = {np.degrees(alpha_w):.4f} deg, F_n = {f_n:.2f} N/m = {f_n / 1e3:.2f} N/mm, "
              f"a = {a * 1e3:.4f} mm, p0 = {2 * f_n / (np.pi * a) / 1e6:.1f} MPa, "
              f"centre distance {pr['center_distance_m'] * 1e3:.4f} mm")
        print("| h at contact | driver elems | driver nodes | driven elems | driven nodes "
              "| u_1 [um] | u_2 [um] | u_1+u_2 [um] | k [N/(mm um)] | time [s] |")
        print("|---|---|---|---|---|---|---|---|---|---|")
        ks = []
        for div in divisors:
            t0 = time.time()
            flat = name.startswith("pair 1") and div == divisors[-1]
            g1 = compute_gear(args.gearsph, spec, 0, alpha_w, f_n, a, a / div,
                              probe_depths=(0.25e-3, 0.5e-3, 1.0e-3) if flat else ())
            g2 = compute_gear(args.gearsph, spec, 1, alpha_w, f_n, a, a / div)
            u_sum = g1["u"] + g2["u"]
            k = f_n / u_sum / 1e9
            ks.append(k)
            print(f"| a/{div} | {g1['nel']} | {g1['nnodes']} | {g2['nel']} | {g2['nnodes']} "
                  f"| {g1['u'] * 1e6:.4f} | {g2['u'] * 1e6:.4f} | {u_sum * 1e6:.4f} | {k:.4f} "
                  f"| {time.time() - t0:.0f} |", flush=True)
            if flat:
                flat_res = g1
        if len(ks) > 1:
            print(f"last refinement changes k by {100 * (ks[-1] - ks[-2]) / ks[-2]:+.3f} %")
        if name.startswith("pair 1"):
            g1 = flat_res
            print("\nFlattening check, driver gear (finest mesh): Delta(d) = u(contact) - u(depth d)")
            print("| d [mm] | Delta_FE [um] | Delta_half-plane [um] | FE / half-plane |")
            print("|---|---|---|---|")
            for d, up in zip(g1["depths"], g1["u_probe"]):
                dfe = g1["u"] - up
                dhp = half_plane_delta(d, f_n, a)
                tag = " (= h, tooth centreline)" if d == g1["depths"][-1] else ""
                print(f"| {d * 1e3:.4f}{tag} | {dfe * 1e6:.4f} | {dhp * 1e6:.4f} | {dfe / dhp:.4f} |")
    if args.global_check:
        global_check(args.gearsph)
    return 0


def global_check(exe):
    """k of pair 1 at a/20 with the element sizes away from the contact halved:
    shows the result does not depend on the mesh of the tooth and the body."""
    spec = next(iter(PAIRS.values()))
    _, alpha_w, f_n, a = pair_setup(exe, spec)
    print("\nGlobal mesh check, pair 1, a/20 at the contact")
    print("| far/tooth size | driver elems | driven elems | u_1 [um] | u_2 [um] | k [N/(mm um)] |")
    print("|---|---|---|---|---|---|")
    for factor in (1.0, 0.5):
        g1 = compute_gear(exe, spec, 0, alpha_w, f_n, a, a / 20, global_factor=factor)
        g2 = compute_gear(exe, spec, 1, alpha_w, f_n, a, a / 20, global_factor=factor)
        k = f_n / (g1["u"] + g2["u"]) / 1e9
        print(f"| m/{4 / factor:.0f} / m/{20 / factor:.0f} | {g1['nel']} | {g2['nel']} "
              f"| {g1['u'] * 1e6:.4f} | {g2['u'] * 1e6:.4f} | {k:.4f} |", flush=True)


if __name__ == "__main__":
    sys.exit(main())
