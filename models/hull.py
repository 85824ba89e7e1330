"""Hull geometry: transverse sections as closed counter-clockwise rings in (y, z) at stations x.

Conventions (physics.md section 5, notes/hydro.md section 1, thesis Appendix A): x from the aft end
forwards, y the starboard half-breadth (the port half is the mirror image), z up from the keel;
all lengths in metres. A half-section runs from the keel (on the centreline, y = 0) up to the
sheer; the ring is the KTH one (``ReadHullGeometry``): starboard points, then (0, z_top), then
the port points reversed, so it is closed and counter-clockwise.

Sources of geometry: :func:`box_hull`, Britfair files (:mod:`models.britfair`), offsets tables
(:func:`read_offsets_csv`), the shipped hulls in ``models/hulls`` and the generator
:func:`round_bilge_hull`. A tabulated GZ curve (:func:`read_gz_table_csv`) is a separate type,
:class:`GZTable`, that skips the geometry.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from gyrostab.models.errors import InputFileError, ParameterError

#: Folder of the hulls shipped with the package.
HULLS_DIR = Path(__file__).resolve().parent / "hulls"

#: Shipped hull names -> file in HULLS_DIR.
SHIPPED_HULLS = {
    "thesis-box": "thesis_box.bri",
    "newt-round-bilge": "newt_round_bilge.bri",
}

#: Thesis main dimensions of NEWT (Table 4.2.1): length, beam, depth in m.
NEWT_LENGTH_M, NEWT_BEAM_M, NEWT_DEPTH_M = 2.5, 1.0, 1.3


@dataclass(frozen=True, eq=False)
class Hull:
    """A symmetric hull given by starboard half-sections.

    ``x``: station positions, m, strictly increasing (aft to fore). ``halves[i]``: (n, 2) array of
    (y, z) points of section i, keel first, y >= 0. ``knuckles[i]``: indices into ``halves[i]``
    where a Britfair curve ends and the next continues it across a knuckle (kept so that writing
    a Britfair file reproduces the curves).
    """

    name: str
    x: np.ndarray
    halves: tuple
    knuckles: tuple = field(default=())

    def __post_init__(self):
        object.__setattr__(self, "x", np.asarray(self.x, dtype=float))
        halves = tuple(np.asarray(h, dtype=float).reshape(-1, 2) for h in self.halves)
        object.__setattr__(self, "halves", halves)
        if not self.knuckles:
            object.__setattr__(self, "knuckles", tuple(() for _ in halves))
        validate_sections(self.x, halves, where=self.name)

    # ----------------------------------------------------------------- geometry
    @property
    def n_sections(self) -> int:
        return len(self.halves)

    def ring(self, i: int) -> np.ndarray:
        """Closed CCW ring (m, 2) of section i: starboard, (0, z_top), port reversed (KTH)."""
        return half_to_ring(self.halves[i])

    def rings(self) -> list[np.ndarray]:
        return [self.ring(i) for i in range(self.n_sections)]

    @property
    def length_m(self) -> float:
        return float(self.x[-1] - self.x[0])

    @property
    def beam_m(self) -> float:
        return 2.0 * max(float(h[:, 0].max()) for h in self.halves)

    @property
    def z_min_m(self) -> float:
        return min(float(h[:, 1].min()) for h in self.halves)

    @property
    def z_max_m(self) -> float:
        return max(float(h[:, 1].max()) for h in self.halves)

    @property
    def depth_m(self) -> float:
        return self.z_max_m - self.z_min_m

    def section_areas(self) -> np.ndarray:
        """Full (both sides) area of every section, m^2 (shoelace, notes/hydro.md section 3)."""
        return np.array([_shoelace(r)[0] for r in self.rings()])

    def volume_m3(self) -> float:
        """Volume enclosed by the hull up to the sheer, m^3 (trapezoid along x)."""
        return float(np.trapezoid(self.section_areas(), self.x))

    @property
    def box_dims(self) -> tuple[float, float, float] | None:
        """(L, B, D) in m if every section is the same rectangle on z = 0 (a box), else None."""
        b = self.beam_m / 2.0
        d = self.z_max_m
        if self.z_min_m != 0.0 or b <= 0:
            return None
        for h in self.halves:
            if abs(_shoelace(half_to_ring(h))[0] - 2 * b * d) > 1e-9 * max(1.0, b * d):
                return None
            if abs(h[:, 0].max() - b) > 1e-12 or abs(h[:, 1].max() - d) > 1e-12:
                return None
        return (self.length_m, 2 * b, d)

    def scaled(self, length: float | None = None, beam: float | None = None,
               depth: float | None = None, name: str | None = None) -> "Hull":
        """The hull stretched to the given length, beam and depth (m); None keeps a dimension."""
        sx = 1.0 if length is None else _positive("length", length) / self.length_m
        sy = 1.0 if beam is None else _positive("beam", beam) / self.beam_m
        sz = 1.0 if depth is None else _positive("depth", depth) / self.depth_m
        x = self.x[0] + (self.x - self.x[0]) * sx
        halves = tuple(np.column_stack([h[:, 0] * sy, self.z_min_m + (h[:, 1] - self.z_min_m) * sz])
                       for h in self.halves)
        return Hull(name or self.name, x, halves, self.knuckles)


@dataclass(frozen=True, eq=False)
class GZTable:
    """A GZ curve tabulated by other stability software: heel in rad (0..pi) and GZ in m.

    ``gm0_m`` is the initial slope, from the file if given there, else fitted (see
    :func:`read_gz_table_csv`).
    """

    name: str
    angles_rad: np.ndarray
    gz_m: np.ndarray
    gm0_m: float

    @property
    def angles_deg(self) -> np.ndarray:
        return np.degrees(self.angles_rad)

    def gz_at(self, angles_rad) -> np.ndarray:
        """GZ in m at the given heels (rad), linear interpolation; odd in heel."""
        a = np.asarray(angles_rad, dtype=float)
        lim = float(self.angles_rad[-1])
        if np.any(np.abs(a) > lim + 1e-9):
            raise ParameterError("angles_deg", float(np.degrees(np.abs(a).max())),
                                 f"0..{math.degrees(lim):g} deg", "outside the tabulated GZ curve")
        return np.sign(a) * np.interp(np.abs(a), self.angles_rad, self.gz_m)


# ----------------------------------------------------------------------- helpers
def _positive(key, value) -> float:
    v = float(value)
    if not (v > 0 and math.isfinite(v)):
        raise ParameterError(key, value, "a positive number of metres")
    return v


def _shoelace(ring: np.ndarray) -> tuple[float, float, float]:
    """Area, y_c, z_c of a closed ring (notes/hydro.md section 3, shoelace formulas)."""
    y, z = ring[:, 0], ring[:, 1]
    y1, z1 = np.roll(y, -1), np.roll(z, -1)
    cross = y * z1 - y1 * z
    a = 0.5 * cross.sum()
    if a == 0:
        return 0.0, 0.0, 0.0
    return float(a), float(((y + y1) * cross).sum() / (6 * a)), float(((z + z1) * cross).sum() / (6 * a))


def half_to_ring(half: np.ndarray) -> np.ndarray:
    """KTH ring of a starboard half-section: starboard, (0, z_top), port reversed (2n+1 points)."""
    port = half[::-1] * np.array([-1.0, 1.0])
    return np.vstack([half, [[0.0, half[-1, 1]]], port])


def _segments_cross(p, q, r, s) -> bool:
    """True if segments pq and rs cross properly (strict orientation test)."""
    def orient(a, b, c):
        return (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0])
    d1, d2 = orient(r, s, p), orient(r, s, q)
    d3, d4 = orient(p, q, r), orient(p, q, s)
    eps = 1e-14
    return ((d1 > eps and d2 < -eps) or (d1 < -eps and d2 > eps)) and \
           ((d3 > eps and d4 < -eps) or (d3 < -eps and d4 > eps))


def _self_intersects(poly: np.ndarray) -> bool:
    """True if two non-adjacent edges of the open polyline ``poly`` cross."""
    keep = np.ones(len(poly), bool)
    keep[1:] = np.any(np.diff(poly, axis=0) != 0, axis=1)
    p = poly[keep]
    n = len(p) - 1
    for i in range(n):
        for j in range(i + 2, n):
            if _segments_cross(p[i], p[i + 1], p[j], p[j + 1]):
                return True
    return False


def validate_sections(x: np.ndarray, halves, where: str = "hull") -> None:
    """Reject sections that are open, self-intersecting, non-monotone or badly ordered.

    Rules (physics.md section 5, thesis Appendix A): stations strictly increasing; each half-section
    has at least 2 points, starts on the centreline (y = 0, else the section is open at the keel),
    has y >= 0, z non-decreasing from keel to sheer, and does not cross itself.
    """
    x = np.asarray(x, dtype=float)
    if x.ndim != 1 or len(x) != len(halves) or len(x) < 2:
        raise ParameterError("sections", len(halves), "at least 2 sections, one per station x",
                             f"{where}: {len(x)} stations for {len(halves)} sections")
    if not np.all(np.isfinite(x)) or np.any(np.diff(x) <= 0):
        raise ParameterError("stations", x.tolist(), "strictly increasing x (aft to fore)",
                             f"{where}: non-monotone stations")
    for i, (xi, h) in enumerate(zip(x, halves)):
        tag = f"{where}: section {i} at x = {xi:g} m"
        if h.shape[0] < 2 or not np.all(np.isfinite(h)):
            raise ParameterError("section", i, "at least 2 finite (y, z) points", tag)
        if abs(h[0, 0]) > 1e-12:
            raise ParameterError("section", i, "a first (keel) point on the centreline y = 0",
                                 f"{tag} is open at the keel: first point y = {h[0, 0]:g}")
        if np.any(h[:, 0] < 0):
            raise ParameterError("section", i, "half-breadths y >= 0 (starboard half)",
                                 f"{tag} crosses the centreline")
        if _self_intersects(h):
            raise ParameterError("section", i, "a simple (non-self-intersecting) outline",
                                 f"{tag} is self-intersecting")
        if np.any(np.diff(h[:, 1]) < -1e-12):
            k = int(np.argmax(np.diff(h[:, 1]) < -1e-12)) + 1
            raise ParameterError("section", i, "z non-decreasing from keel to sheer",
                                 f"{tag} is non-monotone at point {k}")


# ------------------------------------------------------------------ hull sources
def box_hull(length: float = NEWT_LENGTH_M, beam: float = NEWT_BEAM_M,
             depth: float = NEWT_DEPTH_M, name: str | None = None) -> Hull:
    """A box L x B x D (m): two rectangular sections at x = 0 and x = L (thesis chapter 4 box)."""
    L, B, D = _positive("length", length), _positive("beam", beam), _positive("depth", depth)
    half = np.array([[0.0, 0.0], [B / 2, 0.0], [B / 2, D]])
    return Hull(name or f"box {L:g}x{B:g}x{D:g}", np.array([0.0, L]), (half, half.copy()),
                ((1,), (1,)))


def round_bilge_hull(length: float = NEWT_LENGTH_M, beam: float = NEWT_BEAM_M,
                     depth: float = NEWT_DEPTH_M, n_sections: int = 40, bilge_radius: float = 0.3,
                     points_per_bilge: int = 10, end_taper: float = 0.35, rocker: float = 0.12,
                     name: str = "NEWTRB") -> Hull:
    """A slender round-bilge hull of NEWT's main dimensions (thesis Table 4.2.1), reproducible.

    Each section: flat bottom from the keel, a quarter-circle bilge of radius r, a vertical side to
    the sheer at z = depth. Towards the ends the half-breadth shrinks by ``1 - end_taper xi^4`` and the
    keel rises by ``rocker xi^4`` (m), xi = 2x/L - 1 in [-1, 1]; the bilge radius is scaled with the
    half-breadth. Lengths in m. Used to generate ``models/hulls/newt_round_bilge.bri``.
    """
    xs = np.linspace(0.0, length, n_sections)
    halves = []
    for x in xs:
        xi = 2 * x / length - 1
        b = beam / 2 * (1 - end_taper * xi ** 4)
        r = min(bilge_radius * b / (beam / 2), b, depth)
        zk = rocker * xi ** 4
        t = np.linspace(-np.pi / 2, 0.0, points_per_bilge)
        bilge = np.column_stack([b - r + r * np.cos(t), zk + r + r * np.sin(t)])
        bilge[0] = (b - r, zk)
        bilge[-1] = (b, zk + r)
        pts = [[0.0, zk]] + bilge.tolist() + [[b, depth]]
        halves.append(np.array(pts))
    return Hull(name, xs, tuple(halves))


def read_offsets_csv(path) -> Hull:
    """An offsets table: CSV rows ``x, y, z`` (station, half-breadth, height; m).

    Rows of one station are consecutive, keel first; a header line and ``#`` comments are allowed.
    Errors name the line and what was expected (:class:`models.errors.InputFileError`).
    """
    rows = _read_csv_numbers(path, 3, "x, y, z (station, half-breadth, height in m)")
    xs, halves, cur, seen = [], [], [], set()
    for line_no, (x, y, z) in rows:
        if not xs or x != xs[-1]:
            if x in seen:
                raise InputFileError(path, line_no, f"the rows of station x = {x:g} to be "
                                                    "consecutive (stations must increase)")
            if xs and x < xs[-1]:
                raise InputFileError(path, line_no, f"x >= {xs[-1]:g} (stations must increase "
                                                    "aft to fore)")
            if cur:
                halves.append(np.array(cur))
            seen.add(x)
            xs.append(x)
            cur = []
        cur.append((y, z))
    if cur:
        halves.append(np.array(cur))
    if len(xs) < 2:
        raise InputFileError(path, None, "at least 2 stations")
    return Hull(Path(path).stem, np.array(xs), tuple(halves))


def _read_csv_numbers(path, ncols: int, what: str) -> list:
    """(line number, tuple of floats) for the data rows of a CSV file with ``ncols`` columns."""
    try:
        text = Path(path).read_text()
    except OSError as exc:
        raise InputFileError(path, None, f"a readable file ({exc.strerror})") from None
    out = []
    for k, raw in enumerate(text.splitlines(), start=1):
        line = raw.split("#", 1)[0].strip()
        if not line:
            continue
        cells = [c.strip() for c in line.replace(";", ",").split(",")]
        try:
            vals = tuple(float(c) for c in cells)
        except ValueError:
            if not out and all(c and not _is_number(c) for c in cells):
                continue  # header line
            raise InputFileError(path, k, f"{ncols} numbers: {what}; got {raw.strip()!r}") from None
        if len(vals) != ncols or not all(math.isfinite(v) for v in vals):
            raise InputFileError(path, k, f"{ncols} numbers: {what}; got {raw.strip()!r}")
        out.append((k, vals))
    if not out:
        raise InputFileError(path, None, f"data rows of {ncols} numbers: {what}")
    return out


def _is_number(s: str) -> bool:
    try:
        float(s)
        return True
    except ValueError:
        return False


def csv_columns(path) -> int:
    """Number of columns of the first data row of a CSV file (2: GZ table, 3: offsets)."""
    try:
        lines = Path(path).read_text().splitlines()
    except OSError as exc:
        raise InputFileError(path, None, f"a readable file ({exc.strerror})") from None
    for raw in lines:
        line = raw.split("#", 1)[0].strip()
        if line:
            cells = line.replace(";", ",").split(",")
            if all(_is_number(c.strip()) for c in cells):
                return len(cells)
    raise InputFileError(path, None, "CSV data rows")


def read_gz_table_csv(path, gm0_m: float | None = None) -> GZTable:
    """A tabulated GZ curve: CSV rows ``heel_deg, gz_m``, heels increasing within 0..180 deg.

    A missing 0 deg row is added with GZ = 0. ``gm0_m`` (the slope at 0, m/rad) is taken from a
    comment ``# gm0_m = value`` if the file has one, else from ``gm0_m``, else fitted as
    GZ = GM0 phi + a phi^3 (odd, physics.md section 5) to the points up to 10 deg.
    """
    rows = _read_csv_numbers(path, 2, "heel_deg, gz_m")
    text = Path(path).read_text()
    for raw in text.splitlines():
        s = raw.strip().lstrip("#").strip().replace(" ", "")
        if raw.strip().startswith("#") and s.lower().startswith("gm0_m="):
            try:
                gm0_m = float(s.split("=", 1)[1])
            except ValueError:
                pass
    ang, gz = [], []
    for line_no, (a, g) in rows:
        if not 0.0 <= a <= 180.0:
            raise InputFileError(path, line_no, f"a heel in 0..180 deg; got {a:g}")
        if ang and a <= ang[-1]:
            raise InputFileError(path, line_no, f"heel > {ang[-1]:g} deg (heels must increase)")
        ang.append(a)
        gz.append(g)
    if ang[0] > 0:
        ang.insert(0, 0.0)
        gz.insert(0, 0.0)
    if abs(gz[0]) > 1e-6:
        raise InputFileError(path, rows[0][0], f"GZ = 0 at 0 deg heel; got {gz[0]:g}")
    if len(ang) < 3:
        raise InputFileError(path, None, "at least 2 heels besides 0 deg")
    a = np.radians(ang)
    g = np.array(gz)
    if gm0_m is None:
        sel = (a > 0) & (a <= math.radians(10.0) + 1e-12)
        if sel.sum() >= 2:
            M = np.column_stack([a[sel], a[sel] ** 3])
            gm0_m = float(np.linalg.lstsq(M, g[sel], rcond=None)[0][0])
        else:
            gm0_m = float(g[1] / a[1])
    return GZTable(Path(path).stem, a, g, float(gm0_m))


def load_hull(spec, length: float | None = None, beam: float | None = None,
              depth: float | None = None) -> Hull:
    """A hull from ``spec``: "box", a shipped name (:data:`SHIPPED_HULLS`), a .bri or offsets .csv,
    or a triangle mesh file (.stl, .obj, .ply, .off: a :class:`models.mesh.MeshHull`).

    For "box" the dimensions default to NEWT's (2.5 x 1.0 x 1.3 m); any other hull is stretched to
    the dimensions given (m), so the thesis's beam families apply to every hull.
    """
    from gyrostab.models.britfair import read_britfair

    s = str(spec)
    if s == "box":
        return box_hull(length or NEWT_LENGTH_M, beam or NEWT_BEAM_M, depth or NEWT_DEPTH_M)
    if s in SHIPPED_HULLS:
        hull = read_britfair(HULLS_DIR / SHIPPED_HULLS[s])
        hull = Hull(s, hull.x, hull.halves, hull.knuckles)
    else:
        p = Path(s)
        suffix = p.suffix.lower()
        if suffix in (".bri", ".txt"):
            hull = read_britfair(p)
        elif suffix == ".csv":
            if p.exists() and csv_columns(p) == 2:
                raise ParameterError("hull", s, "a hull geometry (offsets x, y, z)",
                                     "this CSV is a tabulated GZ curve; use load_hull_or_table")
            hull = read_offsets_csv(p)
        elif suffix in (".stl", ".obj", ".ply", ".off"):
            from gyrostab.models.mesh import read_mesh_file

            hull = read_mesh_file(p)
        else:
            raise ParameterError("hull", s, "box, " + ", ".join(SHIPPED_HULLS)
                                 + ", a .bri Britfair file, an offsets .csv file or a mesh file "
                                   "(.stl, .obj, .ply, .off)")
    if length is None and beam is None and depth is None:
        return hull
    return hull.scaled(length, beam, depth)


def load_hull_or_table(spec, length=None, beam=None, depth=None) -> Hull | GZTable:
    """Like :func:`load_hull`, but a 2-column CSV is read as a tabulated GZ curve (:class:`GZTable`)."""
    s = str(spec)
    if s.lower().endswith(".csv") and Path(s).exists() and csv_columns(s) == 2:
        return read_gz_table_csv(s)
    return load_hull(spec, length, beam, depth)
