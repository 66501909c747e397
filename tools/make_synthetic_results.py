#!/usr/bin/env python3
"""Writes a small synthetic troutsweep results file (results_schema/results.schema.json, schema 1)
for the tests and the examples of `troutsweep plot`. Nothing in it is simulated: the fields are
analytic, chosen so that a test knows the answer.

Sweep: a grid of t_act (Φ = 18°, 36°, …, 360°: 20 values, the full circle) × CDT (0.05, 0.10, …,
0.50 TBC: 10 values) at TBC = 500 ts, t_deact = 0.7 t_act. The mean speed has ONE maximum, at
(--peak-phi, --peak-cdt), which may lie between grid nodes:
    U_mean(Φ, C) = 0.2 + exp(κ (cos(Φ − Φ0) − 1)) · exp(−(C − C0)² / (2 σ²))  [BL/s]
with κ = 2.5 (a von Mises bump, periodic in Φ) and σ = 0.1 TBC. The work grows with CDT,
W = 1e-4 (0.5 + 3 C)(1 + 0.3 sin(Φ + 7°)) J; the reward is U/U_ref − W/W_ref with the medians as
references. Three points are marked failed (diverged, hit_wall): NaN in /maps, but a huge
U_mean, W_active and reward (50) in /points, as a broken episode might leave them, so that a
figure that forgets to check the status shows it.

Series (--series-points, default the fastest grid point and two others): t_s, the neural
excitation of SPEC §5 and the activation from its first-order dynamics (σ_act 10 ms, σ_deact
40 ms), the carangiform envelope A(s) = 2 (0.02 − 0.0825 s + 0.1625 s²) L peak-to-peak (Kern &
Koumoutsakos 2006 amplitude, doubled), a DKE(t) ramp, and travelling-wave force maps
f_x, f_y [t × s] over the last two cycles. The first series point also gets a vorticity
snapshot pair FILE_point<id>_vorticity.{h5,xmf} in the layout of io::XdmfWriter, with a body
outline and a reverse Kármán street of Lamb–Oseen vortices, named by the attribute
snapshots_file of its /series group (with --series-style fsi: FILE_vorticity.{h5,xmf}, unnamed,
as `troutsweep simulate` writes it).

    /usr/bin/python3 tools/make_synthetic_results.py out/synthetic.h5 --peak-phi 140 --peak-cdt 0.32
"""
import argparse
import hashlib
import json
import os

import h5py
import numpy as np

TBC_TS = 500.0
H_TS = TBC_TS / 2
N_PHI, N_CDT = 20, 10
KAPPA, SIGMA_CDT = 2.5, 0.1
N_MYO = 7
L_M = 0.1
STR = h5py.string_dtype("utf-8")
FAILED = {7: ("diverged", "|u| = 0.31 lu/ts > 0.3 lu/ts at t = 3.2 s"),
          55: ("hit_wall", "snout within 0.2 L of the left wall at t = 8.1 s"),
          128: ("diverged", "NaN in the fluid at t = 1.7 s")}


def u_mean(phi_deg, cdt_tbc, phi0, cdt0):
    dphi = np.radians(phi_deg - phi0)
    return 0.2 + np.exp(KAPPA * (np.cos(dphi) - 1.0)) * np.exp(-(cdt_tbc - cdt0) ** 2 / (2 * SIGMA_CDT ** 2))


def work_j(phi_deg, cdt_tbc):
    # the 7° shift keeps the values distinct on the 18° grid (no ties at the terciles)
    return 1e-4 * (0.5 + 3.0 * cdt_tbc) * (1.0 + 0.3 * np.sin(np.radians(phi_deg + 7.0)))


def mode_name(t_act, t_deact, cdt):
    def f(v):
        return f"{v:.3f}".rstrip("0").rstrip(".")
    return f"{f(t_act)}-{f(t_deact)}-{f(cdt)}"


def excitation(t_ts, t_act, t_deact, cdt):
    """u [14 × T] of SPEC §5: right side in [onset_i, offset_i) of every cycle, left H later."""
    u = np.zeros((2 * N_MYO, len(t_ts)))
    for side, shift in ((0, 0.0), (1, H_TS)):
        tau = np.mod(t_ts - shift, TBC_TS)
        started = t_ts - shift >= 0
        for i in range(N_MYO):
            xi = i / (N_MYO - 1)
            on, off = t_act * xi, cdt + t_deact * xi
            if off > on:
                u[side * N_MYO + i] = ((tau >= on) & (tau < off) & started).astype(float)
    return u


def activation(u, dt_s, sigma_act=0.010, sigma_deact=0.040):
    """dα/dt = (u − α)/σ, σ = σ_act (0.5 + 1.5α) if u > α else σ_deact / (0.5 + 1.5α) (SPEC §4)."""
    a = np.zeros_like(u)
    for k in range(1, u.shape[1]):
        prev = a[:, k - 1]
        sig = np.where(u[:, k - 1] > prev, sigma_act * (0.5 + 1.5 * prev), sigma_deact / (0.5 + 1.5 * prev))
        a[:, k] = prev + dt_s * (u[:, k - 1] - prev) / sig
    return np.clip(a, 0.0, 1.0)


def put(group, name, data, units, dims=None, description=None, dtype=None):
    ds = group.create_dataset(name, data=np.asarray(data, dtype=dtype) if dtype else data)
    if units is not None:
        ds.attrs["units"] = units
    if dims is not None:
        ds.attrs.create("dims", dims, dtype=STR)
    if description is not None:
        ds.attrs["description"] = description
    return ds


# series names and axis labels: "schema" — coordinates named like the axis labels, [14 × T]
# muscle arrays; "fsi" — as src/fsi/episode.cpp names them ([T × 14], labels t/station/bin with
# coordinates t_s, envelope_s_l, force_map_t_s, force_map_s_l)
STYLES = {
    "schema": {"t": ("t_s", ["t_s"]), "exc": ("excitation", ["muscle", "t_s"]),
               "act": ("activation", ["muscle", "t_s"]), "s": ("s_l", ["s_l"]),
               "env": ("envelope_l", ["s_l"]), "dke": ("dke_j", "J", ["t_s"]),
               "tf": ("t_force_s", ["t_force_s"]), "sf": ("s_force_l", ["s_force_l"]),
               "fx": ("fx_n_m", ["t_force_s", "s_force_l"]), "fy": ("fy_n_m", ["t_force_s", "s_force_l"]),
               "muscle_first": True},
    "fsi": {"t": ("t_s", ["t"]), "exc": ("muscle_excitation", ["t", "muscle"]),
            "act": ("muscle_activation", ["t", "muscle"]), "s": ("envelope_s_l", ["station"]),
            "env": ("envelope_pp_l", ["station"]), "dke": ("dke_m3_s2", "m^3/s^2", ["t"]),
            "tf": ("force_map_t_s", ["t_force"]), "sf": ("force_map_s_l", ["bin"]),
            "fx": ("force_map_fx_n_m", ["t_force", "bin"]), "fy": ("force_map_fy_n_m", ["t_force", "bin"]),
            "muscle_first": False},
}


def write_series(g, t_act, t_deact, cdt, style="schema", duration_s=2.0, dt_s=0.002, myomeres=None):
    f32 = np.float32
    st = STYLES[style]
    if myomeres is not None:
        # the layout the fsi evaluator stores: origin and insertion of the 14 muscles [L]
        start, length = myomeres
        lo = np.tile(start + length * np.arange(7), 2)
        put(g, "muscle_origin_l", lo, "L", ["muscle"], dtype=f32)
        put(g, "muscle_insertion_l", lo + length, "L", ["muscle"], dtype=f32)
    t = np.arange(0.0, duration_s, dt_s)
    put(g, st["t"][0], t, "s", st["t"][1], dtype=f32)
    u = excitation(t / 1e-3, t_act, t_deact, cdt)
    a = activation(u, dt_s)
    if not st["muscle_first"]:
        u, a = u.T, a.T
    put(g, st["exc"][0], u, "1", st["exc"][1], dtype=f32)
    put(g, st["act"][0], a, "1", st["act"][1], dtype=f32)
    s = np.linspace(0.0, 1.0, 21)
    put(g, st["s"][0], s, "L", st["s"][1], dtype=f32)
    put(g, st["env"][0], 2.0 * (0.02 - 0.0825 * s + 0.1625 * s ** 2), "L", st["env"][1], dtype=f32)
    # the bending wave at the 10 joints (src/fsi/metrics_wave.h): the lag of a sin(2πs/0.95 − ωt)
    # wave, 360° s/0.95 − 90°
    sj = 0.25 + 0.075 * np.arange(10)
    put(g, "joint_s_l", sj, "L", ["joint"], dtype=f32)
    put(g, "joint_phase_deg", 360.0 * sj / 0.95 - 90.0, "deg", ["joint"], dtype=f32)
    omega = 2 * np.pi / (TBC_TS * 1e-3)
    dke = 2e-5 * (1.0 - np.exp(-t / 0.3)) * (1.0 + 0.6 * np.sin(omega * t) ** 2)
    put(g, st["dke"][0], dke, st["dke"][1], st["dke"][2], dtype=f32)
    tf = np.arange(duration_s - 2 * TBC_TS * 1e-3, duration_s, 0.005)
    sb = (np.arange(20) + 0.5) / 20
    put(g, st["tf"][0], tf, "s", st["tf"][1], dtype=f32)
    put(g, st["sf"][0], sb, "L", st["sf"][1], dtype=f32)
    phase = 2 * np.pi * sb[None, :] / 0.95 - omega * tf[:, None]
    amp = 0.05 + 0.6 * sb[None, :] ** 2
    put(g, st["fy"][0], amp * np.sin(phase), "N/m", st["fy"][1], dtype=f32)
    put(g, st["fx"][0], 0.02 - 0.25 * amp * np.sin(2 * phase) ** 2, "N/m", st["fx"][1], dtype=f32)


def outline_at(t_s, snout_x, snout_y, n_side=60):
    """Outline [n × 2] m of a fish heading −x: right side (+y, starboard for heading −x seen from
    +z) snout → tail, then left side tail → snout."""
    s = np.linspace(0.0, 1.0, n_side)
    omega = 2 * np.pi / (TBC_TS * 1e-3)
    a = 0.02 - 0.0825 * s + 0.1625 * s ** 2
    mid_y = snout_y + L_M * a * np.sin(2 * np.pi * s / 0.95 - omega * t_s)
    mid_x = snout_x + L_M * s
    half = L_M * 0.2 * (np.sqrt(s) - s) + 2e-4  # widest (0.05 L) at s = 0.25 L
    right = np.column_stack([mid_x, mid_y + half])
    left = np.column_stack([mid_x, mid_y - half])
    return np.vstack([right, left[::-1][1:-1]])


def write_snapshots(path_h5, times_s, nx=300, ny=100, dx=0.005):
    """The io::XdmfWriter layout: /snapshots/<k:06d>/{vorticity [ny][nx], outline [n][2]}."""
    xs = dx * np.arange(nx)
    ys = dx * np.arange(ny)
    X, Y = np.meshgrid(xs, ys)
    snout_x, snout_y = 0.6, 0.25
    with h5py.File(path_h5, "w") as f:
        root = f.create_group("snapshots")
        for k, t in enumerate(times_s):
            g = root.create_group(f"{k:06d}")
            w = np.zeros_like(X)
            tail = snout_x + L_M
            for n in range(8):  # reverse Kármán street behind the tail, shed twice a cycle
                cx = tail + 0.02 + 0.045 * n
                cy = snout_y + (0.018 if n % 2 == 0 else -0.018)
                sign = -1.0 if n % 2 == 0 else 1.0
                r2 = (X - cx) ** 2 + (Y - cy) ** 2
                core = 0.008 * (1 + 0.15 * n)
                w += sign * 60.0 / (1 + 0.2 * n) * np.exp(-r2 / core ** 2)
            o = outline_at(t, snout_x, snout_y)
            ds = g.create_dataset("vorticity", data=w.astype(np.float32))
            ds.attrs["time_s"] = t
            ds.attrs["units"] = "1/s"
            do = g.create_dataset("outline", data=o.astype(np.float32))
            do.attrs["time_s"] = t
            do.attrs["units"] = "m"
    name = os.path.basename(path_h5)
    steps = []
    for k, t in enumerate(times_s):
        steps.append(f"""   <Grid Name="snapshot_{k}" GridType="Uniform">
    <Time Value="{t}"/>
    <Topology TopologyType="2DCoRectMesh" Dimensions="{ny} {nx}"/>
    <Geometry GeometryType="ORIGIN_DXDY">
     <DataItem Format="XML" Dimensions="2">0 0</DataItem>
     <DataItem Format="XML" Dimensions="2">{dx} {dx}</DataItem>
    </Geometry>
    <Attribute Name="vorticity" Center="Node">
     <DataItem Format="HDF" Dimensions="{ny} {nx}" NumberType="Float" Precision="4">{name}:/snapshots/{k:06d}/vorticity</DataItem>
    </Attribute>
   </Grid>""")
    xmf = ('<?xml version="1.0"?>\n<Xdmf Version="3.0">\n <Domain>\n  <Grid Name="vorticity" '
           'GridType="Collection" CollectionType="Temporal">\n' + "\n".join(steps)
           + "\n  </Grid>\n </Domain>\n</Xdmf>\n")
    with open(os.path.splitext(path_h5)[0] + ".xmf", "w") as f:
        f.write(xmf)


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("out", help="results file to write (.h5); overwritten")
    p.add_argument("--peak-phi", type=float, default=140.0, help="Φ0 of the speed maximum [deg]")
    p.add_argument("--peak-cdt", type=float, default=0.32, help="CDT0 of the speed maximum [TBC]")
    p.add_argument("--series-points", default="auto",
                   help="comma-separated point ids with series, 'none', or 'auto'")
    p.add_argument("--series-style", choices=sorted(STYLES), default="schema",
                   help="series names and axis labels (see STYLES)")
    p.add_argument("--no-maps", action="store_true", help="leave out /maps (rebuilt from /points)")
    p.add_argument("--no-snapshots", action="store_true", help="no vorticity snapshot file")
    p.add_argument("--single", action="store_true",
                   help="a one-point file like `troutsweep simulate` writes (mode 60-41-220)")
    p.add_argument("--phi-max", type=float, default=360.0,
                   help="keep the grid's Φ ≤ this [deg] (a sector instead of the full circle)")
    p.add_argument("--drop", action="append", default=[], help="HDF5 path to delete afterwards")
    p.add_argument("--myomeres", default=None, metavar="START,LENGTH",
                   help="store a myomere layout [L] in the series (muscle_origin_l, muscle_insertion_l)")
    a = p.parse_args()
    myomeres = tuple(float(x) for x in a.myomeres.split(",")) if a.myomeres else None

    if a.single:
        t_act = np.array([60.0])
        t_deact = np.array([41.0])
        cdt = np.array([220.0])
    else:
        phi_nodes = 360.0 * np.arange(1, N_PHI + 1) / N_PHI
        n_phi = int(np.sum(phi_nodes <= a.phi_max + 1e-9))
        ta, cc = np.meshgrid(H_TS * np.arange(1, n_phi + 1) / N_PHI,
                             TBC_TS * np.arange(1, N_CDT + 1) / N_CDT / 2, indexing="ij")
        t_act, cdt = ta.ravel(), cc.ravel()
        t_deact = 0.7 * t_act
    n = len(t_act)
    phi = 360.0 * t_act / H_TS
    cdt_tbc = cdt / TBC_TS
    status = ["ok"] * n
    message = [""] * n
    if not a.single:
        for k, (st, msg) in FAILED.items():
            if k < n:
                status[k], message[k] = st, msg
    bad = np.array([s != "ok" for s in status])
    u = u_mean(phi, cdt_tbc, a.peak_phi, a.peak_cdt)
    w = work_j(phi, cdt_tbc)
    u[bad] = np.nan
    w[bad] = np.nan
    reward = u / np.nanmedian(u) - w / np.nanmedian(w)
    duration_s = 10.0
    metrics = [
        ("u_mean_bl_s", u, "BL/s", "mean forward speed"),
        ("u_cruise_bl_s", 1.05 * u, "BL/s", "speed over the last 2 cycles"),
        ("work_active_j", w, "J", "active muscular work"),
        ("power_mean_w", w / duration_s, "W", "mean active power"),
        ("cost_of_transport_j_kg_m", w / (0.0109 * u * L_M * duration_s), "J/(kg m)", "cost of transport"),
        ("re", u * L_M * L_M / 1e-6, "1", "Reynolds number"),
        ("strouhal", 0.3 + 0.05 * np.cos(np.radians(phi)), "1", "Strouhal number"),
        ("reward", reward, "1", "reward"),
    ]
    study = {"name": "synthetic", "strategy": {"type": "grid"}, "note": "synthetic test data"}
    study_json = json.dumps(study, sort_keys=True)

    os.makedirs(os.path.dirname(os.path.abspath(a.out)), exist_ok=True)
    with h5py.File(a.out, "w") as f:
        for k, v in (("tool_version", "synthetic"), ("study_name", "synthetic"),
                     ("study_json", study_json),
                     ("study_sha256", hashlib.sha256(study_json.encode()).hexdigest()),
                     ("evaluator", "synthetic"), ("backend", "analytic"), ("hardware", "none"),
                     ("strategy", "grid" if not a.single else "list"),
                     ("created_utc", "2026-01-01T00:00:00Z"), ("updated_utc", "2026-01-01T00:00:00Z")):
            f.attrs.create(k, v, dtype=STR)
        f.attrs.create("schema_version", 1, dtype=np.int32)
        f.attrs.create("points_total", n, dtype=np.int64)
        f.attrs.create("points_done", n, dtype=np.int64)
        f.attrs.create("complete", 1, dtype=np.int32)
        pts = f.create_group("points")
        pts.attrs.create("metric_names", [m[0] for m in metrics], dtype=STR)
        put(pts, "id", np.arange(n, dtype=np.int64), "1")
        for name, v, unit in (("t_act_ts", t_act, "ts"), ("t_deact_ts", t_deact, "ts"),
                              ("cdt_ts", cdt, "ts"), ("tbc_ts", np.full(n, TBC_TS), "ts"),
                              ("phase_lag_deg", phi, "deg"), ("cdt_tbc", cdt_tbc, "TBC")):
            put(pts, name, v.astype(np.float64), unit)
        xi = np.arange(N_MYO) / (N_MYO - 1)
        onset = t_act[:, None] * xi[None, :]
        put(pts, "myomere_onset_phase", onset / H_TS, "H")
        put(pts, "myomere_duration_ts", cdt[:, None] + t_deact[:, None] * xi[None, :] - onset, "ts")
        pts.create_dataset("mode", data=[mode_name(*x) for x in zip(t_act, t_deact, cdt)], dtype=STR)
        pts.create_dataset("status", data=status, dtype=STR)
        pts.create_dataset("message", data=message, dtype=STR)
        for name, v, unit, desc in metrics:
            # failed points keep the (meaningless, here huge) metrics of their broken episode in
            # the point table, as evaluators may record them; /maps has NaN there (schema)
            v = np.where(bad, 50.0, v) if name in ("u_mean_bl_s", "work_active_j", "reward") else v
            put(pts, name, v.astype(np.float64), unit, description=desc)

        if not a.single and not a.no_maps:
            mp = f.create_group("maps")
            shape = (n // N_CDT, N_CDT)
            put(mp, "phase_lag_deg", phi.reshape(shape)[:, 0], "deg")
            put(mp, "cdt_tbc", cdt_tbc.reshape(shape)[0, :], "TBC")
            put(mp, "point_id", np.arange(n, dtype=np.int64).reshape(shape), "1")
            for name, v, unit, _ in metrics:
                if name in ("u_mean_bl_s", "work_active_j", "reward"):
                    put(mp, name, v.reshape(shape), unit)

        if a.series_points == "auto":
            ids = [0] if a.single else [int(np.nanargmax(u))] + [k for k in (33, 171) if k < n]
        elif a.series_points == "none":
            ids = []
        else:
            ids = [int(x) for x in a.series_points.split(",")]
        if ids:
            ser = f.create_group("series")
            for j, pid in enumerate(ids):
                g = ser.create_group(str(pid))
                g.attrs.create("id", pid, dtype=np.int64)
                write_series(g, t_act[pid], t_deact[pid], cdt[pid], a.series_style, myomeres=myomeres)
                if j == 0 and not a.no_snapshots:
                    stem = os.path.splitext(os.path.abspath(a.out))[0]
                    if a.series_style == "fsi":
                        # as `troutsweep simulate --out FILE.h5 --snapshots K`: FILE_vorticity.h5
                        # beside the results file, not named inside it
                        write_snapshots(f"{stem}_vorticity.h5", [1.5, 1.625, 1.75, 1.875])
                    else:
                        snap = f"{stem}_point{pid}_vorticity.h5"
                        write_snapshots(snap, [1.5, 1.625, 1.75, 1.875])
                        g.attrs.create("snapshots_file", os.path.basename(snap), dtype=STR)
        for path in a.drop:
            del f[path]
    print(a.out)


if __name__ == "__main__":
    main()
