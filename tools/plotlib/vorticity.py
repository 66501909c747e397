"""Vorticity snapshots with the body outline and the active muscles drawn on it.

Snapshots live in the XDMF + HDF5 pair of io::XdmfWriter (src/io/xdmf_writer.h): groups
/snapshots/<k> with vorticity [ny][nx] (attributes time_s, units), optional outline [n][2] (m).
The field is node-centred at (origin_x + i·dx, origin_y + j·dx); origin and dx are read from
attributes (origin_x_m, origin_y_m, dx_m on /snapshots, the root or the dataset) when present,
else from the ORIGIN_DXDY geometry of the .xmf beside the .h5 (XDMF lists y before x).

The snapshot file of a point is found, in this order, from:
  1. the --snapshots option;
  2. an attribute `snapshots_file` (or `snapshots_h5`) of /series/<id> or of the root, a path
     relative to the results file's folder;
  3. beside the results file FILE.h5: FILE_point<id>_vorticity.h5, FILE_vorticity.h5,
     FILE_snapshots.h5 (the last two only for a one-point file).

Active muscles: myomere i spans the arclengths the point stores (muscle_origin_l,
muscle_insertion_l), else SPEC §4's default s ∈ [0.3 + 0.1 i, 0.4 + 0.1 i] L. Its state at a
snapshot's time is the stored excitation series (nearest sample) when the point has one, else
the neural excitation of the activation pattern of SPEC §5 computed from the point's t_act,
t_deact, CDT and TBC (right side excited in [onset_i, offset_i) of each cycle, left side half a
cycle later). A muscle is drawn, on its side of the outline, when excited.

The outline carries no arclength, so it is recovered geometrically: the two outline points
farthest apart are the snout and the tail tip (the head end is the wider one), the two chains
between them are the sides, and s/L is the normalised arclength along each chain. The right
side is the one to the right of the local swimming direction seen from above (+z dorsal),
as muscle::Side defines it.
"""
import os
import xml.etree.ElementTree as ET

import h5py
import numpy as np
from matplotlib.lines import Line2D
from matplotlib.patches import Polygon

from . import style
from .results import ResultsError

MAX_PANELS = 6
N_MYOMERES = 7
RIGHT_COLOUR, LEFT_COLOUR = "#ff7f0e", "#2ca02c"


# ---- locating and reading a snapshot file ----
def is_snapshot_file(path):
    try:
        with h5py.File(path, "r") as f:
            return "snapshots" in f and "points" not in f
    except OSError:
        return False


def locate(results_path, group, point, n_points, explicit=None):
    if explicit:
        return explicit
    base = os.path.dirname(os.path.abspath(results_path))
    for holder in (group, None):
        if holder is None:
            with h5py.File(results_path, "r") as f:
                attrs = dict(f.attrs)
        else:
            attrs = dict(holder.attrs)
        for key in ("snapshots_file", "snapshots_h5"):
            if key in attrs:
                v = attrs[key]
                v = v.decode() if isinstance(v, bytes) else str(v)
                return v if os.path.isabs(v) else os.path.join(base, v)
    stem = os.path.splitext(os.path.abspath(results_path))[0]
    names = [f"{stem}_point{point}_vorticity.h5"]
    if n_points == 1:
        names += [f"{stem}_vorticity.h5", f"{stem}_snapshots.h5"]
    for n in names:
        if os.path.exists(n):
            return n
    return None


def _xmf_geometry(h5_path):
    xmf = os.path.splitext(h5_path)[0] + ".xmf"
    if not os.path.exists(xmf):
        return None
    try:
        root = ET.parse(xmf).getroot()
    except ET.ParseError as e:
        raise ResultsError(f"{xmf}: not readable XML ({e})") from None
    for geo in root.iter("Geometry"):
        kind = geo.get("GeometryType") or geo.get("Type") or ""
        if kind.upper() != "ORIGIN_DXDY":
            continue
        items = [np.array(d.text.split(), dtype=float) for d in geo.iter("DataItem") if d.text]
        if len(items) >= 2 and len(items[0]) == 2 and len(items[1]) == 2:
            (oy, ox), (dy, dx) = items[0], items[1]
            return ox, oy, dx
    return None


class Snapshots:
    def __init__(self, path):
        self.path = path
        try:
            self.h5 = h5py.File(path, "r")
        except OSError as e:
            raise ResultsError(f"{path}: cannot open the vorticity snapshot file ({e})") from None
        if "snapshots" not in self.h5:
            raise ResultsError(f"{path}: /snapshots: missing group of vorticity snapshots "
                               f"(src/io/xdmf_writer.h)")
        self.keys = sorted(self.h5["snapshots"].keys())
        if not self.keys:
            raise ResultsError(f"{path}: /snapshots: no snapshot in the group")
        self.times = []
        for k in self.keys:
            g = self.h5["snapshots"][k]
            if "vorticity" not in g:
                raise ResultsError(f"{path}: /snapshots/{k}/vorticity: missing dataset")
            t = g["vorticity"].attrs.get("time_s", g.attrs.get("time_s", None))
            if t is None:
                raise ResultsError(f"{path}: /snapshots/{k}/vorticity: missing attribute time_s")
            self.times.append(float(np.asarray(t).ravel()[0]))
        first = self.h5["snapshots"][self.keys[0]]["vorticity"]
        self.units = first.attrs.get("units", b"1/s")
        self.units = self.units.decode() if isinstance(self.units, bytes) else str(self.units)
        self.ny, self.nx = first.shape
        self.origin_x, self.origin_y, self.dx = self._geometry(first)

    def _geometry(self, first):
        for holder in (first, self.h5["snapshots"], self.h5):
            a = holder.attrs
            if all(k in a for k in ("origin_x_m", "origin_y_m", "dx_m")):
                return float(a["origin_x_m"]), float(a["origin_y_m"]), float(a["dx_m"])
        geo = _xmf_geometry(self.path)
        if geo is None:
            raise ResultsError(f"{self.path}: cannot place the field: no origin_x_m/origin_y_m/"
                               f"dx_m attributes and no ORIGIN_DXDY geometry in "
                               f"{os.path.splitext(self.path)[0]}.xmf")
        return geo

    def field(self, k):
        return np.asarray(self.h5["snapshots"][self.keys[k]]["vorticity"][()], dtype=float)

    def outline(self, k):
        g = self.h5["snapshots"][self.keys[k]]
        if "outline" not in g:
            return None
        o = np.asarray(g["outline"][()], dtype=float)
        if o.ndim != 2 or o.shape[1] != 2 or len(o) < 6:
            raise ResultsError(f"{self.path}: {g['outline'].name}: expected [n][2] outline "
                               f"points (n ≥ 6), found shape {o.shape}")
        return o

    def close(self):
        self.h5.close()


# ---- outline -> sides and arclength ----
def _chain_resample(chain, n=200):
    seg = np.hypot(*np.diff(chain, axis=0).T)
    s = np.concatenate([[0.0], np.cumsum(seg)])
    f = np.linspace(0.0, 1.0, n)
    x = np.interp(f * s[-1], s, chain[:, 0])
    y = np.interp(f * s[-1], s, chain[:, 1])
    return np.column_stack([x, y]), s[-1]


def body_sides(outline):
    """(right, left, length): each side as [n × 2] points from snout to tail, evenly spaced in
    normalised arclength; length = mean side length (≈ L)."""
    pts = outline
    if np.allclose(pts[0], pts[-1]):
        pts = pts[:-1]
    d = np.hypot(pts[:, None, 0] - pts[None, :, 0], pts[:, None, 1] - pts[None, :, 1])
    i, j = np.unravel_index(np.argmax(d), d.shape)
    i, j = min(i, j), max(i, j)
    a = pts[i:j + 1]
    b = np.concatenate([pts[j:], pts[:i + 1]])[::-1]  # also from point i to point j
    a, la = _chain_resample(a)
    b, lb = _chain_resample(b)
    width = np.hypot(*(a - b).T)
    n = len(width)
    if width[: n // 5].mean() < width[-n // 5:].mean():  # the head end is the wider one
        a, b = a[::-1], b[::-1]
    mid = 0.5 * (a + b)
    fwd = -np.gradient(mid, axis=0)                      # swimming direction: towards the snout
    right_dir = np.column_stack([fwd[:, 1], -fwd[:, 0]])  # heading × ẑ
    if np.sum((a - b) * right_dir) > 0:
        return a, b, 0.5 * (la + lb)
    return b, a, 0.5 * (la + lb)


# ---- muscle state ----
def pattern_excitation(t_s, t_act_ts, t_deact_ts, cdt_ts, tbc_ts, ts_s=1e-3):
    """Neural excitation u[14] (right 0..6, left 7..13) at time t (SPEC §5)."""
    t = t_s / ts_s
    u = np.zeros(2 * N_MYOMERES)
    for side, shift in ((0, 0.0), (1, 0.5 * tbc_ts)):
        if t - shift < 0.0:
            continue
        tau = np.mod(t - shift, tbc_ts)
        for i in range(N_MYOMERES):
            xi = i / (N_MYOMERES - 1)
            on, off = t_act_ts * xi, cdt_ts + t_deact_ts * xi
            if off > on and on <= tau < off:
                u[side * N_MYOMERES + i] = 1.0
    return u


def series_excitation(group):
    """(t [T], u [14 × T]) of the stored excitation series, or None."""
    if group is None:
        return None
    from .series import MUSCLE, NAMES, find  # local: series imports nothing from here
    exc = find(group, *NAMES["excitation"])
    if exc is None or exc.values.ndim != 2:
        return None
    m_axis = exc.axis_with(MUSCLE)
    if m_axis is None or exc.values.shape[m_axis] != 2 * N_MYOMERES:
        return None
    u = exc.values if m_axis == 0 else exc.values.T
    t, _ = exc.coord(1 - m_axis)
    if exc.coords[1 - m_axis] is None:
        return None
    return t, u


# ---- the figure ----
# view window in the fish frame (snout origin, x_f tailward) [L]: the body and the near wake,
# a tighter crop of the wake-metrics window x_f ∈ [−1, 5] L, y_f ∈ [−2, 2] L of SPEC §6
VIEW_XF_L = (-0.5, 3.0)
VIEW_YF_L = (-0.8, 0.8)


def _window(right, left, length):
    """Axis-aligned box (x0, x1, y0, y1) around the view window of the fish frame."""
    snout = 0.5 * (right[0] + left[0])
    tail = 0.5 * (right[-1] + left[-1])
    xf = (tail - snout) / max(np.hypot(*(tail - snout)), 1e-12)
    yf = np.array([-xf[1], xf[0]])
    corners = np.array([snout + length * (a * xf + b * yf) for a in VIEW_XF_L for b in VIEW_YF_L])
    return corners[:, 0].min(), corners[:, 0].max(), corners[:, 1].min(), corners[:, 1].max()


def _common_window(boxes, xs, ys):
    """One window for all panels: the union of the boxes, clipped to the domain."""
    if not boxes:
        return xs[0], xs[-1], ys[0], ys[-1]
    b = np.array(boxes)
    return (max(b[:, 0].min(), xs[0]), min(b[:, 1].max(), xs[-1]),
            max(b[:, 2].min(), ys[0]), min(b[:, 3].max(), ys[-1]))


def draw(index, group, point, mode, snap_path, pattern=None, excitation=None):
    """pattern: (t_act_ts, t_deact_ts, cdt_ts, tbc_ts) or None; excitation: (t, u[14 × T]) or None."""
    name = "vorticity"
    if snap_path is None:
        index.skip(name, "no vorticity snapshot file found for this point (see --snapshots)",
                   point)
        return None
    if not os.path.exists(snap_path):
        raise ResultsError(f"{snap_path}: vorticity snapshot file not found")
    from .series import myomere_spans  # local: series imports nothing from here
    spans = myomere_spans(group)
    snaps = Snapshots(snap_path)
    try:
        return _draw(index, snaps, point, mode, pattern, excitation, spans)
    finally:
        snaps.close()


def _draw(index, snaps, point, mode, pattern, excitation, spans):
    k_all = len(snaps.keys)
    chosen = np.unique(np.linspace(0, k_all - 1, min(k_all, MAX_PANELS)).round().astype(int))
    ncol = 1 if len(chosen) == 1 else 2
    nrow = int(np.ceil(len(chosen) / ncol))
    xs = snaps.origin_x + snaps.dx * np.arange(snaps.nx)
    ys = snaps.origin_y + snaps.dx * np.arange(snaps.ny)

    panels = []
    for k in chosen:
        o = snaps.outline(k)
        panels.append((k, snaps.field(k), o, body_sides(o) if o is not None else None))
    x0, x1, y0, y1 = _common_window([_window(*sd) for _, _, _, sd in panels if sd is not None],
                                    xs, ys)
    # one colour scale for all panels: the 99th percentile of |ω| inside the window
    ix = (xs >= x0) & (xs <= x1)
    iy = (ys >= y0) & (ys <= y1)
    inside = np.concatenate([np.abs(w[np.ix_(iy, ix)]).ravel() for _, w, _, _ in panels])
    inside = inside[np.isfinite(inside)]
    lim = float(np.percentile(inside, 99.0)) if inside.size else 1.0
    lim = lim if lim > 0 else 1.0

    aspect = (y1 - y0) / max(x1 - x0, 1e-12)
    fig = style.new_figure(5.6 * ncol + 1.0, 5.6 * aspect * nrow + 1.3)
    axes = np.atleast_1d(fig.subplots(nrow, ncol, squeeze=False)).ravel()
    muscles_from = None
    for ax, (k, w, o, sides) in zip(axes, panels):
        t = snaps.times[k]
        im = ax.imshow(w, origin="lower", cmap="RdBu_r", vmin=-lim, vmax=lim,
                       extent=(xs[0] - snaps.dx / 2, xs[-1] + snaps.dx / 2,
                               ys[0] - snaps.dx / 2, ys[-1] + snaps.dx / 2),
                       interpolation="bilinear")
        if o is not None:
            ax.add_patch(Polygon(o, closed=True, facecolor="0.8", edgecolor="k", lw=0.8, zorder=3))
        u = None
        if excitation is not None:
            te, ue = excitation
            u = ue[:, int(np.argmin(np.abs(te - t)))]
            muscles_from = "stored excitation series"
        elif pattern is not None:
            u = pattern_excitation(t, *pattern)
            muscles_from = "activation pattern (SPEC §5)"
        if u is not None and sides is not None:
            for side, (chain, colour) in enumerate(((sides[0], RIGHT_COLOUR), (sides[1], LEFT_COLOUR))):
                f = np.linspace(0.0, 1.0, len(chain))
                for i in range(N_MYOMERES):
                    if u[side * N_MYOMERES + i] < 0.5:
                        continue
                    sel = (f >= spans[0][i]) & (f <= spans[1][i])
                    ax.plot(chain[sel, 0], chain[sel, 1], color=colour, lw=3.0,
                            solid_capstyle="butt", zorder=4)
        ax.set_xlim(x0, x1)
        ax.set_ylim(y0, y1)
        ax.set_aspect("equal")
        ax.set_title(f"t = {t:.3f} s", fontsize=10)
        ax.set_xlabel("x [m]")
        ax.set_ylabel("y [m]")
    for ax in axes[len(panels):]:
        ax.set_visible(False)
    cbar = fig.colorbar(im, ax=axes.tolist(), shrink=0.85)
    cbar.set_label(style.unit_label("vorticity ω", snaps.units))
    handles = [Polygon([[0, 0]], facecolor="0.8", edgecolor="k", label="body outline")]
    if muscles_from is not None:
        handles += [Line2D([], [], color=RIGHT_COLOUR, lw=3, label="excited muscle, right side"),
                    Line2D([], [], color=LEFT_COLOUR, lw=3, label="excited muscle, left side")]
    fig.legend(handles=handles, loc="lower center", ncol=3, fontsize=8.5, frameon=False,
               bbox_to_anchor=(0.5, 0.0))
    title = f"Vorticity snapshots — mode {mode} (point {point})" if mode else "Vorticity snapshots"
    if muscles_from is None:
        title += "\n(active muscles not drawn: no excitation series or activation pattern)"
    else:
        title += f"\nmuscles from the {muscles_from}; {len(chosen)} of {k_all} snapshots"
    fig.suptitle(title, fontsize=11)
    fig.get_layout_engine().set(rect=(0, 0.05, 1, 0.95))
    return index.save(fig, "vorticity", point=point, kind="vorticity", mode=mode,
                      snapshot_file=snaps.path, snapshots=[int(k) for k in chosen],
                      myomeres_l=[float(spans[0][0]), float(spans[1][-1])])
