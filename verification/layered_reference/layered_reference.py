#!/usr/bin/python3
"""Independent high-precision reference for axisymmetric multilayer elasticity (issue 22).

A uniform pressure q on a disc of radius a at the surface of N isotropic layers over an elastic
half-space or a rigid base. Formulation (Burmister's): in each layer a Love stress function
phi = J0(k r) k^-3 g(k z') with g(t) = (A + B t) e^t + (C + D t) e^-t, z' = depth below the
layer's top; the half-space keeps C, D only. All layers' constants come from ONE dense linear
system (surface tractions, interface and base conditions), solved by Gaussian elimination in
mpmath with enough digits that the growing exponentials e^{k h} cancel harmlessly; then the
inverse Hankel transforms over k by Gauss-Legendre panels in mpmath. Nothing here comes from the
production C++ code. Conventions, precision and checks: README.md beside this file.

Usage:
  layered_reference.py generate CASE.toml OUT.csv      write the reference table of a case
  layered_reference.py point CASE.toml R_OVER_A Z_OVER_A [SIDE]  print one point
  layered_reference.py generate-all                    every case of tests/reference/layered/
  layered_reference.py converge [CASE.toml...]         every setting doubled: change over a table
  layered_reference.py selfcheck [--full] [--converge] closed forms, rigid-base limits, Burmister's
                       chart, shipped CSVs reproduced (a few rows; --full: all rows; --converge:
                       the convergence study on every case too)
"""
import math
import os
import sys
import tomllib

import mpmath
from mpmath import mp, mpf

# Default numerical settings (pinned: the shipped CSVs were generated with these).
OUT_DPS = 30          # digits of the quadrature and Bessel functions
GUARD_DPS = 30        # digits kept beyond the exponential growth in the linear solve
GL_ORDER = 16         # Gauss-Legendre nodes per panel
PANEL = mpf(2)        # panel width in k, times 1/a (or 1/h_max if a layer is thicker than a)
GRADED = 12           # geometric panels below the first uniform one (ratio 2)
TAIL = 40             # k z at which a depth's integral is cut (integrand ~ e^{-k z})
DISC_RADIUS = 0.01    # a [m]; the load is q = 1 (stresses per unit q)


# ---------------------------------------------------------------------------------------------
# The stack
class Stack:
    """Layers top down: lists of thickness [m], E [Pa], nu, interface at the layer's bottom
    ("bonded" | "frictionless"); base "halfspace" (base_E, base_nu) | "bonded" | "smooth"."""

    def __init__(self, thickness, youngs, poisson, interface, base, base_youngs=None, base_poisson=None):
        # The data are the doubles a TOML reader gets, taken exactly (mpf of a float is exact);
        # the interface depths are their exact sums (at 200 bits).
        with mp.workprec(200):
            self.h = [mpf(float(x)) for x in thickness]
            self.E = [mpf(float(x)) for x in youngs]
            self.nu = [mpf(float(x)) for x in poisson]
            self.interface = list(interface)
            self.base = base
            if base == "halfspace":
                self.E.append(mpf(float(base_youngs)))
                self.nu.append(mpf(float(base_poisson)))
            self.G = [E / (2 * (1 + nu)) for E, nu in zip(self.E, self.nu)]
            self.top = [mpf(0)]
            for h in self.h:
                self.top.append(self.top[-1] + h)   # top[i]: depth of layer i's top; top[N]: base

    @property
    def n_layers(self):
        return len(self.h)

    def snap(self, z):
        """A depth within 1e-12 (relative) of an interface is that interface, exactly."""
        for t in self.top[1:]:
            if abs(float(z) - float(t)) <= 1e-12 * float(t):
                return t
        return mpf(float(z))

    def layer_of(self, z, side):
        """Index of the layer whose solution is reported at depth z (side: above|below|inside)."""
        N = self.n_layers
        for i in range(1, N + 1):
            if z == self.top[i]:
                if side == "above":
                    return i - 1
                if side == "below":
                    if i == N and self.base != "halfspace":
                        raise ValueError(f"depth {z} is the rigid base: no solution below it")
                    return i
                raise ValueError(f"depth {z} is an interface: side must be above or below")
        if side != "inside":
            raise ValueError(f"depth {z} is not an interface: side must be inside")
        if z <= 0:
            raise ValueError("depth must be > 0")
        for i in range(N):
            if z < self.top[i + 1]:
                return i
        if self.base != "halfspace":
            raise ValueError(f"depth {z} lies below the rigid base at {self.top[N]}")
        return N

    def summary(self):
        parts = []
        for i in range(self.n_layers):
            parts.append(f"h={float(self.h[i]):g} E={float(self.E[i]):g} nu={float(self.nu[i]):g} "
                         f"{self.interface[i]}")
        if self.base == "halfspace":
            parts.append(f"halfspace E={float(self.E[-1]):g} nu={float(self.nu[-1]):g}")
        else:
            parts.append(f"rigid {self.base} base")
        return " | ".join(parts)


def read_stack(path):
    """Reads the [substrate] table of a case file (the depostress scene's keys)."""
    with open(path, "rb") as f:
        doc = tomllib.load(f)
    s = doc.get("substrate")
    if s is None or s.get("model") != "layered":
        raise ValueError(f"{path}: expected [substrate] with model = \"layered\"")
    layers = s.get("layers", [])
    if not layers:
        raise ValueError(f"{path}: substrate.layers: expected at least one layer")
    base = s.get("base", "bonded")
    if base not in ("halfspace", "bonded", "smooth"):
        raise ValueError(f"{path}: substrate.base: expected halfspace | bonded | smooth, got {base!r}")
    interface = [L.get("interface", "bonded") for L in layers]
    for i, it in enumerate(interface):
        if it not in ("bonded", "frictionless"):
            raise ValueError(f"{path}: substrate.layers[{i}].interface: expected bonded | frictionless")
    return Stack([L["thickness"] for L in layers], [L["youngs"] for L in layers],
                 [L["poisson"] for L in layers], interface, base,
                 s.get("base_youngs"), s.get("base_poisson"))


# ---------------------------------------------------------------------------------------------
# One Hankel mode: rows of the Love-function fields in terms of (A, B, C, D) at t = k z'.
# With phi = J0(k r) k^-3 g(k z'), Love's relations give the Hankel amplitudes
#   sigma_zz = [(2-nu)(g'''-g') - g'''] J0,   sigma_rz = [g'' - (1-nu)(g''-g)] J1,
#   2 G k u_z = [2(1-nu)(g''-g) - g''] J0,    2 G k u_r = g' J1,
#   sigma_rr + sigma_tt = [2 nu (g'''-g') + g'] J0,   sigma_rr - sigma_tt = -g' J2.
def mode_rows(t, nu):
    e, ei = mpmath.exp(t), mpmath.exp(-t)
    szz = [-e, (1 - 2 * nu - t) * e, ei, (1 - 2 * nu + t) * ei]
    srz = [e, (2 * nu + t) * e, ei, (t - 2 * nu) * ei]
    wz = [-e, (2 - 4 * nu - t) * e, -ei, -(2 - 4 * nu + t) * ei]     # 2 G k u_z
    wr = [e, (1 + t) * e, -ei, (1 - t) * ei]                         # 2 G k u_r  (= g')
    tr = [e, (1 + 4 * nu + t) * e, -ei, (1 + 4 * nu - t) * ei]        # sigma_rr + sigma_tt
    return {"szz": szz, "srz": srz, "wz": wz, "wr": wr, "tr": tr, "g1": wr}


def solve_dense(M, rhs):
    """Gaussian elimination with row equilibration and partial pivoting (mpmath numbers). The
    system is block-banded; loops skip the zeros (each row's last nonzero column is tracked)."""
    n = len(M)
    A = [row[:] + [b] for row, b in zip(M, rhs)]
    last = []
    for row in A:
        s = max(abs(x) for x in row[:n])
        if s == 0:
            raise ArithmeticError("singular system: an empty equation")
        for j in range(n + 1):
            row[j] /= s
        last.append(max(j for j in range(n) if row[j]))
    for c in range(n):
        p = max(range(c, n), key=lambda i: abs(A[i][c]))
        if A[p][c] == 0:
            raise ArithmeticError("singular system")
        A[c], A[p] = A[p], A[c]
        last[c], last[p] = last[p], last[c]
        Ac, piv, lc = A[c], A[c][c], last[c]
        for i in range(c + 1, n):
            Ai = A[i]
            if Ai[c]:
                f = Ai[c] / piv
                for j in range(c, lc + 1):
                    Ai[j] -= f * Ac[j]
                Ai[n] -= f * Ac[n]
                if lc > last[i]:
                    last[i] = lc
    x = [mpf(0)] * n
    for i in range(n - 1, -1, -1):
        s = A[i][n] - sum(A[i][j] * x[j] for j in range(i + 1, last[i] + 1))
        x[i] = s / A[i][i]
    return x


def work_dps(stack, k, guard):
    """Digits for the solve at wavenumber k. Each layer's basis spans e^{+-k z'} over its own
    thickness; with row equilibration and partial pivoting the solve was measured to lose
    k h_max / ln 10 digits (README.md), 1.25 times that is taken. For k h << 1 the basis
    (e^t, t e^t, e^-t, t e^-t) is nearly dependent: 3 log10(1/(k h_min)) more."""
    kf = float(k)
    hmax = max(float(h) for h in stack.h)
    hmin = min(float(h) for h in stack.h)
    extra = 1.25 * kf * hmax / math.log(10)
    if kf * hmin < 1:
        extra += 3 * math.log10(1 / max(kf * hmin, 1e-30))
    return guard + int(math.ceil(extra))


def solve_mode(stack, k, guard=GUARD_DPS):
    """Constants of every layer for a unit surface normal traction amplitude sigma_zz(0) = -1
    (the load presses) and sigma_rz(0) = 0. Returns a list of [A, B, C, D] per layer (the
    half-space base: [0, 0, C, D]), at the working precision."""
    N = stack.n_layers
    hs = stack.base == "halfspace"
    ncol = 4 * N + (2 if hs else 0)
    rows, rhs = [], []

    def put(entries):
        r = [mpf(0)] * ncol
        for (layer, coeffs, scale) in entries:
            if layer == N:   # half-space: columns C, D only
                r[4 * N] += scale * coeffs[2]
                r[4 * N + 1] += scale * coeffs[3]
            else:
                for j in range(4):
                    r[4 * layer + j] += scale * coeffs[j]
        return r

    Gref = stack.G[0]
    top0 = mode_rows(mpf(0), stack.nu[0])
    rows.append(put([(0, top0["szz"], 1)])); rhs.append(mpf(-1))
    rows.append(put([(0, top0["srz"], 1)])); rhs.append(mpf(0))
    for i in range(N):
        bot = mode_rows(k * stack.h[i], stack.nu[i])
        gi = Gref / stack.G[i]
        if i < N - 1 or hs:
            nxt = mode_rows(mpf(0), stack.nu[i + 1])
            gn = Gref / stack.G[i + 1]
            rows.append(put([(i, bot["szz"], 1), (i + 1, nxt["szz"], -1)])); rhs.append(mpf(0))
            rows.append(put([(i, bot["wz"], gi), (i + 1, nxt["wz"], -gn)])); rhs.append(mpf(0))
            if stack.interface[i] == "bonded":
                rows.append(put([(i, bot["srz"], 1), (i + 1, nxt["srz"], -1)])); rhs.append(mpf(0))
                rows.append(put([(i, bot["wr"], gi), (i + 1, nxt["wr"], -gn)])); rhs.append(mpf(0))
            else:
                rows.append(put([(i, bot["srz"], 1)])); rhs.append(mpf(0))
                rows.append(put([(i + 1, nxt["srz"], 1)])); rhs.append(mpf(0))
        else:   # rigid base under the last layer
            rows.append(put([(i, bot["wz"], 1)])); rhs.append(mpf(0))
            if stack.base == "bonded":
                rows.append(put([(i, bot["wr"], 1)])); rhs.append(mpf(0))
            else:
                rows.append(put([(i, bot["srz"], 1)])); rhs.append(mpf(0))
    x = solve_dense(rows, rhs)
    consts = [x[4 * i:4 * i + 4] for i in range(N)]
    if hs:
        consts.append([mpf(0), mpf(0), x[4 * N], x[4 * N + 1]])
    return consts


def mode_fields(stack, consts, k, z, layer):
    """Hankel amplitudes (szz, srz, tr = srr+stt, g1) at depth z in the given layer."""
    t = k * (z - stack.top[layer])
    R = mode_rows(t, stack.nu[layer])
    c = consts[layer]
    return tuple(sum(R[key][j] * c[j] for j in range(4)) for key in ("szz", "srz", "tr", "g1"))


# ---------------------------------------------------------------------------------------------
# Hankel inversion for the uniform disc: with q(r) = int k qhat J0(kr) dk, qhat = q a J1(ka)/k,
#   sigma_zz(r,z) = int_0^inf a J1(ka) S_zz(k,z) J0(kr) dk  (q = 1), likewise sigma_rz with J1,
#   sigma_rr = int a J1(ka) (T J0 - G1 J2)/2 dk, sigma_tt = int a J1(ka) (T J0 + G1 J2)/2 dk.
_gl_cache = {}


def gauss_legendre(n):
    """Nodes and weights on [-1, 1] at the current precision (Newton on P_n)."""
    key = (n, mp.prec)
    if key in _gl_cache:
        return _gl_cache[key]
    nodes = []
    for i in range(1, n + 1):
        x = mpmath.cos(mpmath.pi * (i - mpf(1) / 4) / (n + mpf(1) / 2))
        for _ in range(100):
            p0, p1 = mpf(1), x
            for m in range(2, n + 1):
                p0, p1 = p1, ((2 * m - 1) * x * p1 - (m - 1) * p0) / m
            dp = n * (x * p1 - p0) / (x * x - 1)
            dx = p1 / dp
            x -= dx
            if abs(dx) < mpf(10) ** (-mp.dps - 5):
                break
        p0, p1 = mpf(1), x
        for m in range(2, n + 1):
            p0, p1 = p1, ((2 * m - 1) * x * p1 - (m - 1) * p0) / m
        dp = n * (x * p1 - p0) / (x * x - 1)
        nodes.append((x, 2 / ((1 - x * x) * dp * dp)))
    _gl_cache[key] = nodes
    return nodes


def stresses(stack, a, points, gl_order=GL_ORDER, panel=PANEL, tail=TAIL, guard=GUARD_DPS,
             out_dps=OUT_DPS):
    """points: list of (r, z, side) in metres. Returns a list of (srr, stt, szz, srz) per unit q.
    One linear solve per quadrature node serves every point."""
    with mp.workdps(out_dps):
        a = mpf(float(a))
        pts = []
        for (r, z, side) in points:
            zz = stack.snap(z)
            pts.append((mpf(float(r)), zz, stack.layer_of(zz, side)))
        hmax = max([a] + list(stack.h))
        width = panel / hmax
        depths = sorted({(z, L) for (r, z, L) in pts})
        kcut = {d: tail / d[0] for d in depths}
        kmax = max(kcut.values())
        nodes = gauss_legendre(gl_order)
        acc = [[mpf(0)] * 4 for _ in pts]
        # Panels: geometric towards k = 0 (a stiff film bends over the compliant base on a long
        # length scale ~ (E1/E2) h: the kernels have structure at k << 1/h), then uniform.
        edges = [mpf(0)] + [width / 2 ** m for m in range(GRADED, 0, -1)]
        k0 = width
        while edges[-1] < kmax:
            edges.append(k0)
            k0 += width
        for lo, hi in zip(edges[:-1], edges[1:]):
            for (x, w) in nodes:
                k = lo + (x + 1) * (hi - lo) / 2
                wk = w * (hi - lo) / 2
                live = [d for d in depths if k <= kcut[d]]
                with mp.workdps(work_dps(stack, k, guard)):
                    consts = solve_mode(stack, k, guard)
                    fields = {d: mode_fields(stack, consts, k, d[0], d[1]) for d in live}
                fields = {d: tuple(+v for v in f) for d, f in fields.items()}   # back to out_dps
                weight = wk * a * mpmath.besselj(1, k * a)
                bes = {}
                for idx, (r, z, L) in enumerate(pts):
                    f = fields.get((z, L))
                    if f is None:
                        continue
                    szz, srz, tr, g1 = f
                    if r not in bes:
                        if r == 0:
                            bes[r] = (mpf(1), mpf(0), mpf(0))
                        else:
                            j0, j1 = mpmath.besselj(0, k * r), mpmath.besselj(1, k * r)
                            bes[r] = (j0, j1, 2 * j1 / (k * r) - j0)
                    j0, j1, j2 = bes[r]
                    s = acc[idx]
                    s[0] += weight * (tr * j0 - g1 * j2) / 2
                    s[1] += weight * (tr * j0 + g1 * j2) / 2
                    s[2] += weight * szz * j0
                    s[3] += weight * srz * j1
        return [tuple(s) for s in acc]


# ---------------------------------------------------------------------------------------------
# Independent checks for the homogeneous case.
def johnson_axis(a, z, nu):
    """Uniform disc on a homogeneous half-space, on the axis (Johnson, Contact Mechanics 3.4):
    (srr = stt, szz) per unit q."""
    rho = mpmath.sqrt(a * a + z * z)
    szz = -(1 - z ** 3 / rho ** 3)
    srr = -(1 + 2 * nu - 2 * (1 + nu) * z / rho + z ** 3 / rho ** 3) / 2
    return srr, szz


def boussinesq_point(P, nu, dx, dy, z):
    """Cartesian stresses (xx, yy, zz, xy, yz, zx) at (dx, dy, z) under a point force P pressing
    at the origin (Johnson 3.21 rotated to x, y; z = depth, compression negative)."""
    r2 = dx * dx + dy * dy
    rho = mpmath.sqrt(r2 + z * z)
    c = P / (2 * mpmath.pi)
    s_zz = -3 * c * z ** 3 / rho ** 5
    t_rz_over_r = -3 * c * z * z / rho ** 5          # tau_rz / r
    if r2 == 0:   # on the load's axis: s_rr = s_tt = c (1 - 2 nu) / (2 z^2)
        s = c * (1 - 2 * nu) / (2 * z * z)
        return s, s, s_zz, mpf(0), mpf(0), mpf(0)
    s_rr = c * ((1 - 2 * nu) / r2 * (1 - z / rho) - 3 * z * r2 / rho ** 5)
    s_tt = -c * (1 - 2 * nu) * ((1 - z / rho) / r2 - z / rho ** 3)
    cos2, sin2, cs = dx * dx / r2, dy * dy / r2, dx * dy / r2
    return (s_rr * cos2 + s_tt * sin2, s_rr * sin2 + s_tt * cos2, s_zz, (s_rr - s_tt) * cs,
            t_rz_over_r * dy, t_rz_over_r * dx)


def boussinesq_disc(a, nu, x, z, n_rad=48, n_ang=96):
    """Uniform unit pressure on the disc r < a superposed from Boussinesq point loads by a
    Gauss-Legendre product rule in polar coordinates (the half-disc y' > 0 doubled by the
    symmetry y -> -y of the field point y = 0). Returns (xx, yy, zz, zx)."""
    acc = [mpf(0)] * 4
    gr, ga = gauss_legendre(n_rad), gauss_legendre(n_ang)
    for (u, wu) in gr:
        rp = a * (u + 1) / 2
        for (v, wv) in ga:
            th = mpmath.pi * (v + 1) / 2
            w = wu * wv * (a / 2) * (mpmath.pi / 2) * rp * 2
            s = boussinesq_point(w, nu, x - rp * mpmath.cos(th), -rp * mpmath.sin(th), z)
            acc[0] += s[0]; acc[1] += s[1]; acc[2] += s[2]; acc[3] += s[5]
    return acc


# ---------------------------------------------------------------------------------------------
# Reference tables
RADII = (0, 0.5, 1, 2)    # r / a


def table_points(stack, a):
    """(r, z, side) rows of a case: r in RADII * a; depths: 0.25 a in the top layer if it lies
    above its mid-depth, each layer's mid-depth, each interface from both sides, just above a
    rigid base (0.9 of the last layer), and 0.5 a and 2 a into a half-space base."""
    depths = []
    N = stack.n_layers
    h0 = float(stack.h[0])
    if 0.25 * a < 0.5 * h0:
        depths.append((0.25 * a, "inside"))
    for i in range(N):
        top, bot = float(stack.top[i]), float(stack.top[i + 1])
        depths.append((0.5 * (top + bot), "inside"))
        if i < N - 1 or stack.base == "halfspace":
            depths += [(bot, "above"), (bot, "below")]
        else:
            depths.append((top + 0.9 * (bot - top), "inside"))
    if stack.base == "halfspace":
        H = float(stack.top[N])
        depths += [(H + 0.5 * a, "inside"), (H + 2 * a, "inside")]
    return [(f * a, z, side) for (z, side) in depths for f in RADII]


CSV_COLUMNS = "x,y,z,side,sxx,syy,szz,sxy,syz,szx"


def fmt(v):
    return repr(float(v))


def csv_rows(points, values):
    """Cartesian components at (x = r, y = 0, z): xx = srr, yy = stt, zz, zx = srz; xy = yz = 0."""
    out = []
    for (r, z, side), (srr, stt, szz, srz) in zip(points, values):
        out.append(",".join([fmt(r), "0.0", fmt(z), side, fmt(srr), fmt(stt), fmt(szz), "0.0", "0.0",
                             fmt(srz)]))
    return out


def settings_text(gl_order=GL_ORDER, panel=PANEL, tail=TAIL, guard=GUARD_DPS, out_dps=OUT_DPS):
    return (f"digits {out_dps} (quadrature, Bessel) and {guard} + 1.25 k h_max/ln10 (+ small-k "
            f"extra) in the solve; Gauss-Legendre {gl_order} nodes per panel, panels "
            f"{float(panel):g}/max(a, h_max) wide, {GRADED} geometric panels towards k = 0, cut at "
            f"k z = {tail}")


def generate(case_path, out_path, a=DISC_RADIUS):
    stack = read_stack(case_path)
    points = table_points(stack, a)
    values = stresses(stack, a, points)
    rel = os.path.relpath(case_path, REPO_ROOT) if REPO_ROOT else case_path
    relo = os.path.relpath(out_path, REPO_ROOT) if REPO_ROOT else out_path
    lines = [
        f"# uniform pressure q on a disc of radius a = {a:g} m at the surface, stresses per unit q "
        f"(compression negative, z = depth, points at (x = r, y = 0, z): xx = srr, yy = stt, "
        f"zx = srz)",
        f"# stack (top down): {stack.summary()}",
        f"# side: above|below = the solution of the layer above|below the interface at that depth, "
        f"inside = not an interface",
        f"# {settings_text()}; measured change with all of them doubled < 1e-11 q (README.md)",
        f"# generated by: /usr/bin/python3 verification/layered_reference/layered_reference.py "
        f"generate {rel} {relo}",
        CSV_COLUMNS,
    ]
    lines += csv_rows(points, values)
    with open(out_path, "w") as f:
        f.write("\n".join(lines) + "\n")


def read_csv(path):
    rows = []
    with open(path) as f:
        header = None
        for line in f:
            line = line.strip()
            if not line or line.startswith("#"):
                continue
            if header is None:
                header = line
                if header != CSV_COLUMNS:
                    raise ValueError(f"{path}: header {header!r}, expected {CSV_COLUMNS!r}")
                continue
            c = line.split(",")
            rows.append((float(c[0]), float(c[2]), c[3], [float(v) for v in c[4:]]))
    return rows


REPO_ROOT = os.path.abspath(os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", ".."))
CASES_DIR = os.path.join(REPO_ROOT, "tests", "reference", "layered")
CASES = ("homogeneous", "stiff_film", "compliant_film", "stiff_film_frictionless", "three_layers",
         "two_layers_bonded_base")


# ---------------------------------------------------------------------------------------------
# Self-check (ctest layered_reference_selfcheck) and the convergence study
class Checks:
    def __init__(self):
        self.failed = 0

    def expect(self, what, value, expected, tol):
        err = abs(float(value) - float(expected))
        ok = err <= tol
        self.failed += 0 if ok else 1
        print(f"{'ok  ' if ok else 'FAIL'} {what}: {float(value):.15g} vs {float(expected):.15g} "
              f"(|diff| {err:.2e}, tol {tol:.0e})")


def check_homogeneous(c, a=DISC_RADIUS):
    """Identical layers over the same half-space against closed forms: Johnson 3.4 on the axis
    (srr = stt, szz, srz = 0), Boussinesq point loads superposed over the disc off the axis, and a
    far point against the point load P = q pi a^2."""
    stack = read_stack(os.path.join(CASES_DIR, "homogeneous.toml"))
    nu = stack.nu[0]
    pts = [(0, 1.25 * a, "inside"), (0, 2 * a, "above"), (0, 2 * a, "below"), (0, 3 * a, "inside"),
           (0, 6 * a, "inside"), (a, a, "inside"), (2 * a, 2 * a, "below"), (0.5 * a, 3 * a, "inside"),
           (20 * a, 20 * a, "inside")]
    vals = stresses(stack, a, pts)
    with mp.workdps(OUT_DPS):
        A = mpf(a)
        for (r, z, side), v in zip(pts[:5], vals[:5]):
            srr, szz = johnson_axis(A, mpf(z), nu)
            tag = f"homogeneous r=0 z={z / a:g}a {side}"
            c.expect(tag + " szz (Johnson)", v[2], szz, 1e-12)
            c.expect(tag + " srr (Johnson)", v[0], srr, 1e-12)
            c.expect(tag + " stt (Johnson)", v[1], srr, 1e-12)
            c.expect(tag + " srz", v[3], 0, 1e-15)
        for (r, z, side), v in zip(pts[5:8], vals[5:8]):
            b = boussinesq_disc(A, nu, mpf(r), mpf(z))
            tag = f"homogeneous r={r / a:g}a z={z / a:g}a {side}"
            for j, name in enumerate(("srr", "stt", "szz", "srz")):
                c.expect(f"{tag} {name} (Boussinesq over the disc)", v[j], b[j], 1e-12)
        # Far away the disc is the point load P = q pi a^2, to O((a/rho)^2) relative.
        (r, z, side), v = pts[8], vals[8]
        P = mpmath.pi * A * A
        b = boussinesq_point(P, nu, mpf(r), mpf(0), mpf(z))
        rho2 = (r * r + z * z) / (a * a)
        scale = max(abs(float(x)) for x in b)
        for j, bj in zip(range(4), (b[0], b[1], b[2], b[5])):
            name = ("srr", "stt", "szz", "srz")[j]
            c.expect(f"homogeneous r=20a z=20a {name} (point load, tol 3 (a/rho)^2 max|sigma|)", v[j], bj,
                     3 / rho2 * scale)


def check_tables(c, a=DISC_RADIUS, full=False):
    """The shipped CSVs: interface properties on every row, and rows recomputed by the script
    (a few per case; --full: all)."""
    for case in CASES:
        stack = read_stack(os.path.join(CASES_DIR, case + ".toml"))
        rows = read_csv(os.path.join(CASES_DIR, case + ".csv"))
        expected_pts = table_points(stack, a)
        if [(float(r), float(z), s) for (r, z, s) in expected_pts] != [(r, z, s) for (r, z, s, _) in rows]:
            c.failed += 1
            print(f"FAIL {case}.csv: its points are not table_points() of {case}.toml")
            continue
        # sigma_zz continuous, sigma_rz continuous (bonded) or zero (frictionless) at interfaces.
        by = {(r, z, s): v for (r, z, s, v) in rows}
        for (r, z, s, v) in rows:
            if s != "above" or (r, z, "below") not in by:
                continue
            w = by[(r, z, "below")]
            i = [float(t) for t in stack.top].index(z) - 1
            tag = f"{case} r={r / a:g}a interface z={z / a:g}a"
            c.expect(tag + " szz above = below", v[2], w[2], 1e-12)
            if stack.interface[i] == "bonded":
                c.expect(tag + " szx above = below", v[5], w[5], 1e-12)
                # u_r continuous: eps_rr, eps_tt equal on both faces, so srr, stt jump as Hooke's
                # law of the two materials says (compared as E_above * strain, units of q).
                Ea, na, Eb, nb = (float(x) for x in (stack.E[i], stack.nu[i], stack.E[i + 1], stack.nu[i + 1]))
                for (p, q_, name) in ((0, 1, "eps_rr"), (1, 0, "eps_tt")):
                    ea = (v[p] - na * (v[q_] + v[2])) / Ea
                    eb = (w[p] - nb * (w[q_] + w[2])) / Eb
                    c.expect(tag + f" E1 {name} above = below", Ea * ea, Ea * eb, 1e-11)
            else:
                c.expect(tag + " szx above = 0", v[5], 0, 1e-12)
                c.expect(tag + " szx below = 0", w[5], 0, 1e-12)
        if full:
            pick = rows
        else:   # the deepest depth of the table: cheapest to recompute
            zmax = max(z for (r, z, s, v) in rows)
            pick = [row for row in rows if row[1] == zmax and row[0] in (0.0, a)]
        vals = stresses(stack, a, [(r, z, s) for (r, z, s, v) in pick])
        for (r, z, s, v), w in zip(pick, vals):
            for j, name in ((0, "sxx"), (1, "syy"), (2, "szz"), (5, "szx")):
                c.expect(f"{case}.csv r={r / a:g}a z={z / a:g}a {s} {name} reproduced", w[[0, 1, 2, None, None, 3][j]],
                         v[j], 1e-12)


def check_burmister(c):
    """Burmister's two-layer chart (nu = 0.5 in both layers), as quoted in course notes on his
    theory (README.md): on the axis at the interface, a/h1 = 1, sigma_z = 65 % of q for
    E1/E2 = 1 and 8 % for E1/E2 = 100; read off a chart, so +-1 % of q."""
    a = 0.01
    for ratio, quoted in ((1, 0.65), (100, 0.08)):
        stack = Stack([a], [ratio * 1e9], [0.5], ["bonded"], "halfspace", 1e9, 0.5)
        v = stresses(stack, a, [(0, a, "above")])[0]
        c.expect(f"Burmister chart a/h1 = 1, E1/E2 = {ratio}: -szz at the interface on the axis",
                 -v[2], quoted, 0.01)


def check_rigid_limit(c, a=DISC_RADIUS):
    """A rigid base is the limit of a stiff half-space: case (v)'s layers on a half-space 1e6
    times stiffer than the last layer (bonded) give the bonded rigid base, and with a
    frictionless last interface the smooth one, to O(E_layer / E_base) (measured: 3.7e-7 and
    4.6e-7 q at 1e6, 3.7e-5 and 4.6e-5 at 1e4, i.e. linear in the ratio)."""
    pts = [(0, 0.0125, "inside"), (a, 0.0125, "inside")]
    for base, itf in (("bonded", "bonded"), ("smooth", "frictionless")):
        rigid = Stack([0.005, 0.01], [2e9, 0.5e9], [0.3, 0.4], ["bonded", itf], base)
        stiff = Stack([0.005, 0.01], [2e9, 0.5e9], [0.3, 0.4], ["bonded", itf], "halfspace", 0.5e15, 0.3)
        for (r, z, side), u, w in zip(pts, stresses(rigid, a, pts), stresses(stiff, a, pts)):
            for j, name in enumerate(("srr", "stt", "szz", "srz")):
                c.expect(f"rigid {base} base vs half-space 1e6 stiffer ({itf}) r={r / a:g}a z={z / a:g}a "
                         f"{name}", u[j], w[j], 1e-6)


def converge(case_path, a=DISC_RADIUS):
    """Every setting doubled (digits, nodes per panel, panel density, tail): max change over the
    table, in units of q."""
    stack = read_stack(case_path)
    pts = table_points(stack, a)
    base = stresses(stack, a, pts)
    fine = stresses(stack, a, pts, gl_order=2 * GL_ORDER, panel=PANEL / 2, tail=int(1.5 * TAIL),
                    guard=2 * GUARD_DPS, out_dps=2 * OUT_DPS)
    worst = max(abs(x - y) for u, w in zip(base, fine) for x, y in zip(u, w))
    print(f"{os.path.basename(case_path)}: {len(pts)} points, max change with the settings doubled "
          f"{float(worst):.2e} q")
    return worst


def main(argv):
    if len(argv) >= 3 and argv[0] == "generate":
        generate(argv[1], argv[2])
    elif argv[:1] == ["generate-all"]:
        for case in CASES:
            generate(os.path.join(CASES_DIR, case + ".toml"), os.path.join(CASES_DIR, case + ".csv"))
            print("wrote", case + ".csv")
    elif argv[:1] == ["converge"]:
        worst = max(converge(p) for p in (argv[1:] or [os.path.join(CASES_DIR, c + ".toml") for c in CASES]))
        return 0 if worst < 1e-11 else 1
    elif len(argv) >= 4 and argv[0] == "point":
        stack = read_stack(argv[1])
        r, z = float(argv[2]) * DISC_RADIUS, float(argv[3]) * DISC_RADIUS
        v = stresses(stack, DISC_RADIUS, [(r, z, argv[4] if len(argv) > 4 else "inside")])[0]
        print(CSV_COLUMNS)
        print(csv_rows([(r, z, argv[4] if len(argv) > 4 else "inside")], [v])[0])
    elif argv[:1] == ["selfcheck"]:
        full = "--full" in argv
        c = Checks()
        check_homogeneous(c)
        check_rigid_limit(c)
        check_burmister(c)
        check_tables(c, full=full)
        if "--converge" in argv:
            for case in CASES:
                c.expect(f"{case}: change with every setting doubled",
                         converge(os.path.join(CASES_DIR, case + ".toml")), 0, 1e-11)
        print(f"layered_reference selfcheck: {c.failed} failure(s)")
        return 1 if c.failed else 0
    else:
        print(__doc__, file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
