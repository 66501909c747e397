"""Per-point figures from /series/<id>/: muscle activation map, body-wave envelope, DKE(t), and
the hydrodynamic force maps f_x(s,t), f_y(s,t).

A series dataset carries `units` and `dims` attributes (results_schema/results.schema.json):
one label per axis. An axis takes its coordinates from a 1-D dataset of the same group and
length, found in this order: the dataset named like the label ("t_s"); the label plus a unit
suffix ("t" -> "t_s"); a dataset whose own dims are that label and whose name ends like a
coordinate ("…t_s" in s, "…s_l" in L, "…s_m" in m; the one sharing the longest prefix with the
series, e.g. force_map_t_s for force_map_fx_n_m). Without one the axis is drawn by sample index
and the axis label says so. Each axis has a role — time (coordinate in s, or a label t…),
arclength (coordinate in L or m, or a label s…/station/bin) or muscle (14 actuators) — so
[S × T] and [T × S] storage plot the same. Several series names are accepted per figure
(see NAMES), as evaluators name them.
"""
import os

import numpy as np

from . import style
from .results import ResultsError

N_MYOMERES = 7   # SPEC §4; actuators: right 0..6, left 7..13 (muscle/activation_pattern.h)
MYOMERE_START_L = 0.3   # SPEC §4's default layout, for files that do not store theirs
MYOMERE_LENGTH_L = 0.1
TIME, ARCLENGTH, MUSCLE = "time", "arclength", "muscle"

# accepted series names per quantity, first found wins
NAMES = {
    "activation": ("activation", "muscle_activation"),
    "excitation": ("excitation", "muscle_excitation"),
    "envelope": ("envelope_l", "envelope_pp_l", "envelope"),
    "phase": ("joint_phase_deg",),
    "dke": ("dke_j", "dke_m3_s2", "dke"),
    "fx": ("fx_n_m", "force_map_fx_n_m"),
    "fy": ("fy_n_m", "force_map_fy_n_m"),
}
_COORD_ENDINGS = {"s": "t_s", "L": "s_l", "m": "s_m"}


def _attr_text(v):
    if isinstance(v, bytes):
        return v.decode("utf-8", "replace")
    if isinstance(v, np.ndarray) and v.shape == ():
        return _attr_text(v[()])
    return str(v)


def _dims_of(ds):
    dims = ds.attrs.get("dims", None)
    if dims is None:
        return None
    dims = [dims] if isinstance(dims, (str, bytes)) else list(np.atleast_1d(dims))
    return [_attr_text(d) for d in dims]


class Coord:
    def __init__(self, ds):
        self.name = ds.name
        self.values = np.asarray(ds[()], dtype=np.float64)
        self.units = _attr_text(ds.attrs.get("units", ""))


def _common_prefix(a, b):
    return len(os.path.commonprefix([a, b]))


def find_coordinate(group, series_name, dim, n):
    """The 1-D dataset holding the coordinates of axis `dim` (length n) of a series, or None."""
    def one_d(key):
        ds = group[key]
        return hasattr(ds, "shape") and ds.shape == (n,) and key != series_name

    if dim in group and one_d(dim):
        return Coord(group[dim])
    for suffix in ("_s", "_l", "_m"):
        if dim + suffix in group and one_d(dim + suffix):
            return Coord(group[dim + suffix])
    candidates = []
    for key in group:
        if not one_d(key) or _dims_of(group[key]) != [dim]:
            continue
        units = _attr_text(group[key].attrs.get("units", ""))
        if units in _COORD_ENDINGS and key.endswith(_COORD_ENDINGS[units]):
            candidates.append(key)
    if not candidates:
        return None
    best = max(sorted(candidates), key=lambda k: _common_prefix(k, series_name))
    return Coord(group[best])


class Series:
    def __init__(self, group, name):
        ds = group[name]
        self.name = name
        self.path = ds.name
        self.file = ds.file.filename
        self.values = np.asarray(ds[()], dtype=np.float64)
        self.units = _attr_text(ds.attrs.get("units", ""))
        dims = _dims_of(ds)
        self.dims = dims if dims is not None else [f"dim{k}" for k in range(self.values.ndim)]
        if len(self.dims) != self.values.ndim:
            raise ResultsError(f"{self.file}: {self.path}: attribute dims has {len(self.dims)} "
                               f"names {self.dims}, the dataset has {self.values.ndim} axes")
        self.coords = [find_coordinate(group, name, d, self.values.shape[k])
                       for k, d in enumerate(self.dims)]

    def role(self, axis):
        c, d = self.coords[axis], self.dims[axis].lower()
        if c is not None and c.units == "s":
            return TIME
        if c is not None and c.units in ("L", "m"):
            return ARCLENGTH
        if d in ("muscle", "muscles", "actuator", "actuators"):
            return MUSCLE
        if d in ("t", "time") or d.startswith("t_"):
            return TIME
        if d in ("s", "station", "stations", "bin", "bins") or d.startswith("s_"):
            return ARCLENGTH
        if self.values.shape[axis] == 2 * N_MYOMERES:
            return MUSCLE
        return None

    def axis_with(self, role):
        """The one axis with this role, or None."""
        hits = [k for k in range(self.values.ndim) if self.role(k) == role]
        return hits[0] if len(hits) == 1 else None

    def coord(self, axis):
        """(coordinates, axis label) of an axis; sample indices when no coordinate is stored."""
        c = self.coords[axis]
        if c is None:
            return (np.arange(self.values.shape[axis], dtype=float),
                    f"sample index (no coordinate stored for axis '{self.dims[axis]}')")
        role = self.role(axis)
        if role == TIME:
            return c.values, f"time t [{c.units}]"
        if role == ARCLENGTH:
            return c.values, f"arclength s [{c.units}]"
        return c.values, style.unit_label(self.dims[axis], c.units)


def find(group, *names):
    """The first of `names` present in the group, as a Series, or None."""
    for n in names:
        if n in group:
            return Series(group, n)
    return None


def myomere_spans(group):
    """(lo, hi): arrays of N_MYOMERES arclengths [L], where myomere i lies on the straight body.

    From the point's stored layout (muscle_origin_l, muscle_insertion_l: 14 muscles, right side
    first; a model may move its myomeres, as studies/models/trout_calibrated.json does), else
    SPEC §4's default layout [0.3 + 0.1 i, 0.4 + 0.1 i] L.
    """
    if group is not None and "muscle_origin_l" in group and "muscle_insertion_l" in group:
        a = np.asarray(group["muscle_origin_l"][()], dtype=np.float64)
        b = np.asarray(group["muscle_insertion_l"][()], dtype=np.float64)
        if a.shape == b.shape == (2 * N_MYOMERES,) and np.all(np.isfinite(a)) and np.all(np.isfinite(b)):
            return np.minimum(a, b)[:N_MYOMERES], np.maximum(a, b)[:N_MYOMERES]
        raise ResultsError(f"{group.file.filename}: {group.name}/muscle_origin_l, muscle_insertion_l: "
                           f"expected {2 * N_MYOMERES} finite arclengths each, found shapes "
                           f"{a.shape} and {b.shape}")
    i = np.arange(N_MYOMERES)
    return MYOMERE_START_L + MYOMERE_LENGTH_L * i, MYOMERE_START_L + MYOMERE_LENGTH_L * (i + 1)


def _title(what, mode, point):
    return f"{what} — mode {mode} (point {point})"


# ---- muscle activation map ----
def draw_activation(index, group, point, mode):
    name = "activation"
    act = find(group, *NAMES["activation"])
    exc = find(group, *NAMES["excitation"])
    what = "Muscle activation"
    quantity = "activation α"
    if act is None and exc is not None:
        # no activation stored: the map of the neural excitation u instead, said in the title
        act, exc = exc, None
        what, quantity = "Neural excitation (no activation series stored)", "excitation u"
    if act is None:
        index.skip(name, "no series 'activation' or 'excitation' stored for this point", point)
        return None
    if act.values.ndim != 2:
        raise ResultsError(f"{act.file}: {act.path}: expected 2 axes (actuator × time), found "
                           f"shape {act.values.shape}")
    m_axis = act.axis_with(MUSCLE)
    if m_axis is None or act.values.shape[m_axis] != 2 * N_MYOMERES:
        raise ResultsError(f"{act.file}: {act.path}: expected an axis of {2 * N_MYOMERES} "
                           f"actuators (right 0–6, left 7–13), found dims {act.dims} shape "
                           f"{act.values.shape}")
    t_axis = 1 - m_axis
    a = act.values if m_axis == 0 else act.values.T
    t, t_label = act.coord(t_axis)
    u = None
    if exc is not None and exc.values.shape == act.values.shape:
        u = exc.values if m_axis == 0 else exc.values.T

    fig = style.new_figure(8.4, 6.4)
    axes = fig.subplots(2, 1, sharex=True)
    lo, hi = myomere_spans(group)
    centre = 0.5 * (lo + hi)
    for side, (ax, rows) in enumerate(zip(axes, (slice(0, 7), slice(7, 14)))):
        # one cell per sample, centred on its time (samples need not be evenly spaced)
        im = ax.pcolormesh(t, centre, a[rows], cmap="magma", vmin=0.0, vmax=1.0, shading="nearest")
        ax.set_ylim(lo[0], hi[-1])
        if u is not None:
            # the on/off edges of the excitation, one short vertical line per myomere row
            for i, row in enumerate(u[rows]):
                on = row >= 0.5
                edges = np.nonzero(on[1:] != on[:-1])[0]
                ax.vlines(0.5 * (t[edges] + t[edges + 1]), lo[i], hi[i], colors="cyan", linewidths=0.9)
        ax.set_yticks(centre)
        ax.set_yticklabels([f"{i}  ({c:.2f})" for i, c in enumerate(centre)], fontsize=8)
        ax.set_ylabel("myomere  (centre s [L])")
        side_name = ("right", "left")[side]
        ax.set_title(f"{side_name} side (actuators {rows.start}–{rows.stop - 1})", fontsize=10)
    axes[-1].set_xlabel(t_label)
    cbar = fig.colorbar(im, ax=axes, shrink=0.9)
    cbar.set_label(style.unit_label(quantity, act.units or "1"))
    note = "\ncyan: on/off edges of the neural excitation u" if u is not None else ""
    fig.suptitle(_title(what, mode, point) + note, fontsize=11)
    return index.save(fig, name, point=point, kind="activation_map", mode=mode,
                      series=act.path, x_label=t_label, myomeres_l=[float(lo[0]), float(hi[-1])])


# ---- body-wave envelope ----
def draw_envelope(index, group, point, mode):
    name = "envelope"
    env = find(group, *NAMES["envelope"])
    if env is None:
        index.skip(name, f"no series {' or '.join(NAMES['envelope'])} stored for this point", point)
        return None
    if env.values.ndim != 1:
        raise ResultsError(f"{env.file}: {env.path}: expected 1 axis (s), found shape "
                           f"{env.values.shape}")
    s, s_label = env.coord(0)
    a = env.values
    fig = style.new_figure(7.6, 4.4)
    ax = fig.add_subplot()
    lo, hi = myomere_spans(group)
    ax.axvspan(lo[0], hi[-1], color="0.93", lw=0, zorder=0, label="myomeres 0–6")
    ax.fill_between(s, -a / 2, a / 2, color="#4c72b0", alpha=0.4, lw=0, zorder=1,
                    label="±A(s)/2 (swept region)")
    ax.plot(s, a, "-o", color="#4c72b0", ms=3, lw=1.6, zorder=2, label="A(s), peak-to-peak")
    ax.axhline(0.0, color="0.5", lw=0.6)
    ax.annotate(f"tail: {a[-1]:.3g} {env.units}", (s[-1], a[-1]), xytext=(-8, 0),
                textcoords="offset points", fontsize=8.5, ha="right", va="center")
    ax.set_xlabel(s_label)
    ax.set_ylabel(style.unit_label("lateral excursion", env.units))
    ax.set_title(_title("Body-wave envelope (head frame)", mode, point))
    ax.legend(fontsize=8.5, loc="upper left")
    ax.grid(True, color="0.9", lw=0.5)
    extra = {}
    phase = find(group, *NAMES["phase"])
    js = group["joint_s_l"] if "joint_s_l" in group else None
    if phase is not None and js is not None and js.shape == phase.values.shape and phase.values.ndim == 1:
        # the travel of the bending wave: the joints' phase lag behind the first posterior joint
        # (s ≥ 0.45 L, results_schema/metrics.md) against a trout's wave, λ ≈ 0.97 L (Webb,
        # Kostecki & Stevens 1984)
        p = np.asarray(phase.values, dtype=np.float64)
        sj = np.asarray(js[()], dtype=np.float64)
        post = sj >= 0.45 - 1e-9
        if post.sum() >= 2:
            j0 = int(np.argmax(post))
            lag = p - p[j0]
            ax2 = ax.twinx()
            ax2.plot(sj[post], lag[post], "-s", color="#c44e52", ms=3, lw=1.4,
                     label=f"joint phase lag behind s = {sj[j0]:.3g} L")
            ax2.plot(sj[post], 360.0 * (sj[post] - sj[j0]) / 0.97, "--", color="#c44e52", lw=1.0, alpha=0.6,
                     label="a trout's wave, λ = 0.97 L")
            ax2.set_ylabel(style.unit_label("bending-wave phase lag", phase.units or "deg"))
            ax2.legend(fontsize=8.5, loc="center right")
            extra["phase_lag_deg"] = float(lag[-1])
    return index.save(fig, name, point=point, kind="envelope", mode=mode, series=env.path,
                      x_label=s_label, myomeres_l=[float(lo[0]), float(hi[-1])],
                      tail_amplitude=float(a[-1]), **extra)


# ---- deformation kinetic energy ----
def draw_dke(index, group, point, mode):
    name = "dke"
    dke = find(group, *NAMES["dke"])
    if dke is None:
        index.skip(name, f"no series {' or '.join(NAMES['dke'])} stored for this point", point)
        return None
    if dke.values.ndim != 1:
        raise ResultsError(f"{dke.file}: {dke.path}: expected 1 axis (t), found shape "
                           f"{dke.values.shape}")
    t, t_label = dke.coord(0)
    fig = style.new_figure(7.6, 4.2)
    ax = fig.add_subplot()
    ax.fill_between(t, 0.0, dke.values, color="#dd8452", alpha=0.3, lw=0)
    ax.plot(t, dke.values, color="#c44e00", lw=1.2, label="DKE(t)")
    finite = np.isfinite(dke.values)
    if finite.any():
        mean = float(np.mean(dke.values[finite]))
        ax.axhline(mean, color="0.3", ls="--", lw=0.8, label=f"mean {mean:.3g} {dke.units}")
    ax.set_xlabel(t_label)
    ax.set_ylabel(style.unit_label("deformation kinetic energy", dke.units))
    ax.set_title(_title("Deformation kinetic energy", mode, point))
    ax.legend(fontsize=8.5, loc="upper left")
    ax.grid(True, color="0.9", lw=0.5)
    ax.set_xlim(t[0], t[-1])
    ax.set_ylim(bottom=0.0)
    return index.save(fig, name, point=point, kind="dke", mode=mode, series=dke.path,
                      x_label=t_label)


# ---- hydrodynamic force maps ----
def _force_st(f):
    """f [S × T] with its s and t coordinates and labels."""
    if f.values.ndim != 2:
        raise ResultsError(f"{f.file}: {f.path}: expected 2 axes (s, t), found shape "
                           f"{f.values.shape}")
    s_axis = f.axis_with(ARCLENGTH)
    if s_axis is None:
        raise ResultsError(f"{f.file}: {f.path}: cannot tell the arclength axis from dims "
                           f"{f.dims} (expected a coordinate in L or m, or a label s_l)")
    t_axis = 1 - s_axis
    v = f.values if s_axis == 0 else f.values.T
    s, s_label = f.coord(s_axis)
    t, t_label = f.coord(t_axis)
    return v, s, t, s_label, t_label


def draw_force_maps(index, group, point, mode):
    name = "force_maps"
    fx, fy = find(group, *NAMES["fx"]), find(group, *NAMES["fy"])
    if fx is None or fy is None:
        missing = [" or ".join(NAMES[k]) for k, v in (("fx", fx), ("fy", fy)) if v is None]
        index.skip(name, f"no series {'; '.join(missing)} stored for this point", point)
        return None
    fig = style.new_figure(8.4, 6.6)
    axes = fig.subplots(2, 1, sharex=True)
    for ax, f, comp, meaning in ((axes[0], fx, "f_x", "axial, + tailward (drag), − thrust"),
                                 (axes[1], fy, "f_y", "lateral")):
        v, s, t, s_label, t_label = _force_st(f)
        lim = float(np.nanpercentile(np.abs(v), 99.0)) if np.isfinite(v).any() else 1.0
        lim = lim if lim > 0 else 1.0
        mesh = ax.pcolormesh(t, s, v, cmap="RdBu_r", vmin=-lim, vmax=lim, shading="nearest")
        cbar = fig.colorbar(mesh, ax=ax)
        cbar.set_label(style.unit_label(comp, f.units))
        ax.set_ylabel(s_label)
        ax.set_title(f"{comp}(s, t): {meaning}", fontsize=10)
    axes[-1].set_xlabel(t_label)
    fig.suptitle(_title("Hydrodynamic force density on the body", mode, point), fontsize=11)
    return index.save(fig, name, point=point, kind="force_maps", mode=mode,
                      series=[fx.path, fy.path], x_label=t_label, y_label=s_label)
