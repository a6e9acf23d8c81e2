"""Reading depostress run.h5 / stress --from output for the paper figures (docs/user-guide.md "Outputs")."""
import re
import tomllib

import numpy as np


def text(value):
    return value.decode() if isinstance(value, bytes) else str(value)


def scene(f):
    """The resolved scene stored in /scene (every key with its value, defaults included)."""
    raw = f["scene"][()]
    return tomllib.loads(text(raw if not isinstance(raw, np.ndarray) else raw.item()))


def frame_names(f, root="frames"):
    return sorted(f[root].keys())


def frame_times(f, root="frames"):
    return np.array([f[root][n].attrs["time"] for n in frame_names(f, root)])


def nearest_frame(f, t, root="frames"):
    names = frame_names(f, root)
    return names[int(np.argmin(np.abs(frame_times(f, root) - t)))]


def planes(f):
    """Plane sets, shallowest first."""
    names = [n for n in f["sets"] if text(f["sets"][n].attrs["kind"]) == "plane"]
    return sorted(names, key=lambda n: f["sets"][n]["points"][0, 2])


def plane_grid(f, name):
    """(x, y, depth) of a plane set as ny x nx node arrays and the depth."""
    s = f["sets"][name]
    nx, ny = int(s.attrs["nx"]), int(s.attrs["ny"])
    pts = s["points"][:]
    return pts[:, 0].reshape(ny, nx), pts[:, 1].reshape(ny, nx), float(pts[0, 2])


def plane_values(f, frame, name, field="dev_norm"):
    s = f["sets"][name]
    nx, ny = int(s.attrs["nx"]), int(s.attrs["ny"])
    return f["frames"][frame]["stress"][name][field][:].reshape(ny, nx)


def realization_series(f, key):
    """Per-realization time series `key` (k = 0 in /timeseries, k >= 1 under /realizations/)."""
    rows = [f["timeseries"][key][:]]
    if "realizations" in f:
        rows += [f["realizations"][k]["timeseries"][key][:] for k in sorted(f["realizations"])]
    n = min(len(r) for r in rows)
    return np.array([r[:n] for r in rows])


def seeds(sc):
    r = sc.get("realizations", {})
    m = int(r.get("count", 1))
    explicit = list(r.get("seeds", []))
    return explicit[:m] if explicit else [int(sc["simulation"]["seed"]) + k for k in range(m)]


def scene_choices(path):
    """The [choice] comments of a scene file: list of (key or section, comment text)."""
    out, section, last, standalone = [], "", None, False
    with open(path) as fh:
        lines = fh.read().splitlines()
    for line in lines:
        s = line.strip()
        m = re.match(r"^\[\[?([^\]]+)\]\]?", s)
        if m:
            section, last = m.group(1), None
            continue
        if s.startswith("#"):
            body = s.lstrip("#").strip()
            if not section:                                  # the file's header
                continue
            if last is not None and (line.startswith(" ") or standalone):   # continuation
                out[last] = (out[last][0], out[last][1] + " " + body)
                continue
            if "[choice]" in body:
                out.append((f"[{section}]", body.split("[choice]", 1)[1].strip()))
                last, standalone = len(out) - 1, True
            else:
                last = None
            continue
        standalone = False
        km = re.match(r"^([A-Za-z_0-9]+)\s*=\s*([^#]*?)\s*(#(.*))?$", s)
        if km:
            comment = (km.group(4) or "").strip()
            label = f"{section}.{km.group(1)} = {km.group(2)}"
            if "[choice]" in comment:
                out.append((label, comment.split("[choice]", 1)[1].strip()))
                last = len(out) - 1
            elif last is not None and re.match(r"^\s{2,}", km.group(4) or ""):
                # "#     ..." under a [choice] key: the same choice goes on (e.g. z_min, z_max)
                out[last] = (out[last][0] + ", " + label, out[last][1] + " " + comment)
            else:
                last = None
    return out
