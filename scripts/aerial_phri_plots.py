"""Reads a lockstep run from its bag and draws its figures; shared by scripts/plot_run and
scripts/scenario_report.py (one code path for every plot; docs/plots.md describes each figure).

A run is one vehicle namespace of a bag written by the lockstep recorder: every topic is joined to
the odometry by its header stamp (the lockstep contract: an answer to the state t_k is stamped
t_k), so the figures do not depend on the message timing. Units: SI and rad (docs/conventions.md);
the plots show position errors in mm and attitude errors in mrad on their own axes.

The report publishes, latched, a std_msgs/String on <ns>/run_info (YAML: the vehicle's URDF text,
the scripted pushes, the admittance stiffness, the title) that its recorder writes to the bag, so
`plot_run BAG` needs nothing else; without it, `--urdf` gives the rotor limits. Pushes are shaded
when they acted: from the simulator's <ns>/push/applied (stamped with the sim time each push acts
from, a push stamped zero at its arrival), with the run info's scripted pushes the recorder missed;
in older bags from the push topic; else where wrench/true is non-zero."""
import bisect
import json
import math
import os
import struct
import xml.etree.ElementTree as ET

RUN_INFO = "run_info"  # <ns>/run_info, std_msgs/String (YAML), latched by the report
# The topics a report records per vehicle namespace (relative, docs/conventions.md).
RECORDED_TOPICS = ["odometry", "reference/nominal", "reference", "wrench/true", "wrench/estimate",
                   "motor_speed/command", "motor_speed/measured", "push", "push/applied", RUN_INFO]
APPLIED = "push/applied"  # <ns>/push/applied, aerial_phri/AppliedPush: the pushes as the simulator applied them


# --- small SO(3) helpers (quaternions x, y, z, w; R_W_B maps body to world) -------------------
def quat_to_rpy(q):
    """Z-Y-X roll, pitch, yaw (rad) of a unit quaternion (x, y, z, w)."""
    x, y, z, w = q
    roll = math.atan2(2 * (w * x + y * z), 1 - 2 * (x * x + y * y))
    pitch = math.asin(max(-1.0, min(1.0, 2 * (w * y - z * x))))
    yaw = math.atan2(2 * (w * z + x * y), 1 - 2 * (y * y + z * z))
    return roll, pitch, yaw


def quat_angle(q1, q2):
    """Geodesic angle between two unit quaternions, rad (docs/conventions.md: attitude errors)."""
    d = abs(sum(a * b for a, b in zip(q1, q2)))
    return 2 * math.acos(min(1.0, d))


def rotate(q, v):
    """R(q) v."""
    x, y, z, w = q
    r = [[1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
         [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
         [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)]]
    return [sum(r[i][j] * v[j] for j in range(3)) for i in range(3)]


def rotate_inv(q, v):
    """R(q)^T v."""
    return rotate((-q[0], -q[1], -q[2], q[3]), v)


def attitude_error(q_ref, q):
    """Rotation vector of R_ref^T R (body frame of the reference), rad: log map of the error."""
    x1, y1, z1, w1 = -q_ref[0], -q_ref[1], -q_ref[2], q_ref[3]
    x2, y2, z2, w2 = q
    e = (w1 * x2 + x1 * w2 + y1 * z2 - z1 * y2, w1 * y2 - x1 * z2 + y1 * w2 + z1 * x2,
         w1 * z2 + x1 * y2 - y1 * x2 + z1 * w2, w1 * w2 - x1 * x2 - y1 * y2 - z1 * z2)
    if e[3] < 0:
        e = tuple(-c for c in e)
    s = math.sqrt(e[0] ** 2 + e[1] ** 2 + e[2] ** 2)
    if s < 1e-12:
        return [0.0, 0.0, 0.0]
    a = 2 * math.atan2(s, e[3])
    return [a * e[0] / s, a * e[1] / s, a * e[2] / s]


# --- reading a bag -----------------------------------------------------------------------------
class Stream:
    """Messages of one topic by stamp (ns); at(t): the one stamped t, else the newest before."""

    def __init__(self):
        self.data = {}
        self.keys = []

    def add(self, stamp, value):
        self.data.setdefault(stamp, value)  # the recorder writes each stamp once; keep the first

    def finish(self):
        self.keys = sorted(self.data)

    def at(self, stamp, default=None):
        if stamp in self.data:
            return self.data[stamp]
        i = bisect.bisect_right(self.keys, stamp) - 1
        return self.data[self.keys[i]] if i >= 0 else default


# Raw parsers: genpy's deserialisation of ~150 000 messages takes ~10 s on a loaded machine,
# reading only the fields drawn here straight from the serialised bytes about a fifth of that.
_U32 = struct.Struct("<I")
_STAMP = struct.Struct("<III")


def _skip_header(b):
    """(stamp ns, offset after the std_msgs/Header) of a serialised message."""
    _, sec, nsec = _STAMP.unpack_from(b, 0)
    (n,) = _U32.unpack_from(b, 12)
    return sec * 1000000000 + nsec, 16 + n


_FMT = {}  # compiled layouts by (kind, variable lengths): one unpack per message


def _layout(key, fmt):
    st = _FMT.get(key)
    if st is None:
        st = _FMT[key] = struct.Struct(fmt)
    return st


def _raw_odometry(b):
    (n,) = _U32.unpack_from(b, 12)
    (n2,) = _U32.unpack_from(b, 16 + n)
    # seq, stamp, frame_id, child_frame_id, pose (7), covariance (36, skipped), twist (6)
    v = _layout(("odom", n, n2), "<4xII4x%dx4x%dx7d288x6d" % (n, n2)).unpack_from(b, 0)
    return v[0] * 1000000000 + v[1], (v[2:5], v[5:9], v[9:12], v[12:15])


def _raw_wrench(b):
    (n,) = _U32.unpack_from(b, 12)
    v = _layout(("wrench", n), "<4xII4x%dx6d" % n).unpack_from(b, 0)
    return v[0] * 1000000000 + v[1], list(v[2:8])


def _raw_rotor_speeds(b):
    (n,) = _U32.unpack_from(b, 12)
    (m,) = _U32.unpack_from(b, 16 + n)
    v = _layout(("rotors", n, m), "<4xII4x%dx4x%dd" % (n, m)).unpack_from(b, 0)
    return v[0] * 1000000000 + v[1], list(v[2:])


def _raw_reference(b):
    """(stamp, (p, q, v_W, w_W) of the first point or None) of a MultiDOFJointTrajectory."""
    k, o = _skip_header(b)
    (names,) = _U32.unpack_from(b, o)
    o += 4
    for _ in range(names):
        (n,) = _U32.unpack_from(b, o)
        o += 4 + n
    (points,) = _U32.unpack_from(b, o)
    o += 4
    if points == 0:
        return k, None
    (ntf,) = _U32.unpack_from(b, o)
    o += 4
    if ntf == 0:
        return k, None
    tf = struct.unpack_from("<7d", b, o)
    o += ntf * 7 * 8
    (nv,) = _U32.unpack_from(b, o)
    vw = struct.unpack_from("<6d", b, o + 4) if nv else (math.nan,) * 6
    return k, (tf[:3], tf[3:7], vw[:3], vw[3:])


def _raw_applied(b):
    """The fields of an aerial_phri/AppliedPush (times in s)."""
    s0, n0, s1, n1 = struct.unpack_from("<IIII", b, 0)
    o = 16
    strs = []
    for _ in range(3):  # source, event, frame_id
        (n,) = _U32.unpack_from(b, o)
        strs.append(bytes(b[o + 4:o + 4 + n]).decode())
        o += 4 + n
    v = struct.unpack_from("<9d", b, o)
    return dict(t=s0 + 1e-9 * n0, end=s1 + 1e-9 * n1, source=strs[0], event=strs[1], frame=strs[2],
                force=v[0:3], torque=v[3:6], point=v[6:9])


# header length 38, "conn=" id, "op=" 0x02, "time=" sec/nsec, then the data length
_MSG_RECORD = struct.Struct("<II5sII3scI5sQI")


def _record_header(buf, o, n):
    """The fields (name -> bytes) of a bag record header of n bytes at offset o."""
    fields, end = {}, o + n
    while o < end:
        (flen,) = _U32.unpack_from(buf, o)
        name, _, value = bytes(buf[o + 4:o + 4 + flen]).partition(b"=")
        fields[name] = value
        o += 4 + flen
    return fields


def iter_bag_messages(path, topics=None):
    """(topic, type, serialised bytes) of every message on `topics` (None: all), in file order, read straight
    from a ROS bag v2.0 (uncompressed or bz2 chunks, as rosbag writes them): rosbag's own reader
    spends most of its time building index and time objects this never needs. Raises ValueError
    on anything else (the caller then uses rosbag)."""
    import bz2
    with open(path, "rb") as f:
        data = memoryview(f.read())
    if bytes(data[:13]) != b"#ROSBAG V2.0\n":
        raise ValueError("not a ROS bag v2.0")
    conns = {}  # connection id -> (topic, type)
    wanted = None if topics is None else set(topics)

    def records(buf, o, end):
        while o + 4 <= end:
            (hl,) = _U32.unpack_from(buf, o)
            h = _record_header(buf, o + 4, hl)
            o += 4 + hl
            (dl,) = _U32.unpack_from(buf, o)
            yield h, o + 4, dl
            o += 4 + dl

    def messages(buf, o, end):
        # Message data records as rosbag writes them (header fields conn, op, time in this
        # order): one unpack each; anything else through the general record parser.
        while o + _MSG_RECORD.size <= end:
            f = _MSG_RECORD.unpack_from(buf, o)
            if not (f[0] == 38 and f[2] == b"conn=" and f[5] == b"op=" and f[6] == b"\x02" and f[8] == b"time="):
                break
            d = o + _MSG_RECORD.size
            tt = conns.get(f[3])
            if tt is not None and (wanted is None or tt[0] in wanted):
                yield tt[0], tt[1], buf[d:d + f[10]]
            o = d + f[10]
        else:
            if o >= end:
                return
        for h, d, dl in records(buf, o, end):
            op = h.get(b"op")
            if op == b"\x07":  # connection: its type is in the data, a header of its own
                c = _U32.unpack_from(h[b"conn"])[0]
                topic = h[b"topic"].decode()
                conns[c] = (topic, _record_header(buf, d, dl).get(b"type", b"").decode())
            elif op == b"\x02":  # message data
                c = _U32.unpack_from(h[b"conn"])[0]
                topic, typ = conns.get(c, (None, None))
                if topic is not None and (wanted is None or topic in wanted):
                    yield topic, typ, buf[d:d + dl]
            if op == b"\x07":  # back to the fast path after a connection record
                yield from messages(buf, d + dl, end)
                return

    for h, d, dl in records(data, 13, len(data)):
        op = h.get(b"op")
        if op == b"\x05":  # chunk
            comp = h.get(b"compression", b"none")
            if comp == b"none":
                yield from messages(data, d, d + dl)
            elif comp == b"bz2":
                raw = memoryview(bz2.decompress(data[d:d + dl]))
                yield from messages(raw, 0, len(raw))
            else:
                raise ValueError("chunk compression %s" % comp.decode())
# The type each kind of topic has (docs/conventions.md) and its raw parser.
_RAW = {"odom": ("nav_msgs/Odometry", _raw_odometry),
        "nominal": ("trajectory_msgs/MultiDOFJointTrajectory", _raw_reference),
        "shaped": ("trajectory_msgs/MultiDOFJointTrajectory", _raw_reference),
        "true": ("geometry_msgs/WrenchStamped", _raw_wrench),
        "estimate": ("geometry_msgs/WrenchStamped", _raw_wrench),
        "command": ("aerial_phri/RotorSpeeds", _raw_rotor_speeds),
        "measured": ("aerial_phri/RotorSpeeds", _raw_rotor_speeds)}


class VehicleRun:
    """One vehicle namespace of a recorded run."""

    def __init__(self, ns):
        self.ns = ns
        self.odom, self.nominal, self.shaped = Stream(), Stream(), Stream()
        self.true, self.estimate = Stream(), Stream()
        self.command, self.measured = Stream(), Stream()
        self.push_msgs = []  # (stamp s, duration s, force, torque, frame) as the simulator got them
        self.applied = []  # dicts of <ns>/push/applied (AppliedPush): t, end (s; 0 = held), source, event, frame, force, torque
        self.info = {}  # <ns>/run_info
        self._rows = None

    def finish(self):
        for s in (self.odom, self.nominal, self.shaped, self.true, self.estimate, self.command,
                  self.measured):
            s.finish()

    def rows(self):
        """One row per odometry stamp: t, p, q, v_B, w_B (odometry twist, body), nom, shp (references: p, q, v_W, w_W),
        true, est (body wrench; est NaN without an estimate), cmd, meas (rad/s)."""
        if self._rows is not None:
            return self._rows
        out = []
        nan6 = [math.nan] * 6
        have_est = bool(self.estimate.keys)
        for k in self.odom.keys:
            p, q, v_B, w_B = self.odom.data[k]
            hold = (p, q, (0.0, 0.0, 0.0), (0.0, 0.0, 0.0))
            nom = self.nominal.at(k, hold)
            # The controller flies reference/nominal when no admittance runs.
            shp = self.shaped.at(k, nom) if self.shaped.keys else nom
            out.append(dict(t=k * 1e-9, p=p, q=q, v_B=v_B, w_B=w_B, nom=nom, shp=shp,
                            true=self.true.at(k, [0.0] * 6),
                            est=self.estimate.at(k, nan6) if have_est else nan6,
                            cmd=self.command.at(k, None), meas=self.measured.at(k, None)))
        self._rows = out
        return out

    def has_estimate(self):
        return bool(self.estimate.keys)

    def has_shaped(self):
        return bool(self.shaped.keys)

    def push_spans(self):
        """(start, end, label) of every push, s, when it acted: from the simulator's push/applied
        (each push from the sim time it was applied: a push stamped zero at its arrival), plus the
        run info's scripted pushes that have no applied message (sent before the recorder
        listened: they act at their stamps); without push/applied, from the push topic (older
        bags) or the run info alone; else the spans where wrench/true is non-zero."""
        t_last = self.odom.keys[-1] * 1e-9 if self.odom.keys else None
        if self.applied or (not self.push_msgs and self.info.get("pushes")):
            return applied_spans(self.applied, self.info.get("pushes") or [], t_last)
        spans = []
        msgs = sorted(self.push_msgs)
        for i, (t0, dur, f, tau, frame) in enumerate(msgs):
            if not any(f) and not any(tau):
                continue  # a release
            t_next = msgs[i + 1][0] if i + 1 < len(msgs) else (t_last if t_last is not None else t0)
            end = t0 + dur if dur > 0 else t_next
            spans.append((t0, min(end, t_next), _push_label(f, tau, frame)))
        if spans or msgs or "pushes" in self.info:  # the report's run info lists every push (maybe none)
            return spans
        # No push record: where wrench/true is non-zero (this includes ground contact).
        start = None
        for r in self.rows():
            on = math.sqrt(sum(x * x for x in r["true"][:3])) > 1e-6 or \
                math.sqrt(sum(x * x for x in r["true"][3:])) > 1e-6
            if on and start is None:
                start = r["t"]
            elif not on and start is not None:
                spans.append((start, r["t"], "wrench/true"))
                start = None
        if start is not None:
            spans.append((start, self.rows()[-1]["t"], "wrench/true"))
        return spans

    def rotor_limits(self):
        """(omega_min, omega_max) rad/s from the URDF text in the run info, or None."""
        urdf = self.info.get("urdf_text")
        return rotor_limits_from_urdf(urdf) if urdf else None


def _push_label(f, tau, frame, source=""):
    parts = []
    if any(f):
        parts.append("F [%s] N" % ", ".join("%.3g" % x for x in f))
    if any(tau):
        parts.append("tau [%s] N m" % ", ".join("%.3g" % x for x in tau))
    who = "the script (run info)" if source == "run_info" else source
    return " ".join(parts) + " (%s)" % (frame or "world") + (" from %s" % who if who else "")


# A scripted push (run info) and an applied one are the same push when they start this close (s) with the same wrench.
MATCH_TOLERANCE = 1e-6


def applied_spans(applied, scripted, t_last=None):
    """(start, end, label) of the pushes, s, when they acted, each source on its own (a source's
    push lasts until its duration ends, its next push or release, or the simulator stopped it
    beyond the contact stroke; pushes of different sources add and overlap). applied: dicts
    {t, end, source, event, frame, force, torque} as <ns>/push/applied carries them; scripted: the
    run info's pushes ({t, duration, force, torque, frame}); one without an applied message (the
    recorder was not yet listening) acts from its stamp t, as the source of the other scripted
    pushes (or "run_info"). t_last: the end of the run (s), for pushes still held."""
    by_source = {}
    for a in applied:
        by_source.setdefault(a["source"], []).append(dict(a))
    script_source = None
    missing = []
    for p in scripted:
        t = float(p["t"])
        f = tuple(float(x) for x in p.get("force", (0, 0, 0)))
        tau = tuple(float(x) for x in p.get("torque", (0, 0, 0)))
        hit = next((a for a in applied if a.get("event") == "accepted" and abs(a["t"] - t) <= MATCH_TOLERANCE
                    and all(abs(x - y) <= 1e-9 for x, y in zip(tuple(a["force"]) + tuple(a["torque"]), f + tau))),
                   None)
        if hit is not None:
            script_source = hit["source"]
        else:
            dur = float(p.get("duration", 0.0))
            missing.append(dict(t=t, end=t + dur if dur > 0 else 0.0, source=None, event="accepted",
                                frame=p.get("frame", "world"), force=f, torque=tau))
    for m in missing:
        m["source"] = script_source or "run_info"
        by_source.setdefault(m["source"], []).append(m)
    spans = []
    for source, items in by_source.items():
        items.sort(key=lambda a: a["t"])  # stable: of two at one stamp the later one replaces
        for i, a in enumerate(items):
            if a.get("event") != "accepted" or (not any(a["force"]) and not any(a["torque"])):
                continue  # a release, or the stroke's stop
            t_next = next((b["t"] for b in items[i + 1:] if b["t"] >= a["t"]), None)
            if t_next is not None and t_next <= a["t"]:
                continue  # replaced at once
            ends = [x for x in (a["end"] if a.get("end", 0) > 0 else None, t_next, t_last) if x is not None]
            end = min(ends) if ends else a["t"]
            if end > a["t"]:
                spans.append((a["t"], end, _push_label(a["force"], a["torque"], a.get("frame"), source)))
    spans.sort()
    return spans


def rotor_limits_from_urdf(text):
    """omega_min, omega_max (rad/s) of the aerial_phri:multirotor element of a URDF text."""
    root = ET.fromstring(text)
    for el in root.iter():
        if el.tag.endswith("}multirotor") or el.tag == "multirotor":
            return float(el.get("omega_min", "nan")), float(el.get("omega_max", "nan"))
    return None


def read_bag(path, namespaces=None):
    """{ns: VehicleRun} of a bag (namespaces: those with an odometry topic unless given) and
    {ns: run info} (none when the bag has no <ns>/run_info). Topics of another type than the topic contract's
    are skipped."""
    try:
        msgs = list(iter_bag_messages(path, None))
    except (ValueError, KeyError, struct.error):
        import rosbag  # python3-rosbag (Debian): any bag its own reader does not handle
        with rosbag.Bag(path) as bag:
            msgs = [(t, raw[0], raw[1]) for t, raw, _ in bag.read_messages(raw=True)]
    if namespaces is None:
        namespaces = sorted({t[:-len("/odometry")] for t, typ, _ in msgs
                             if t.endswith("/odometry") and typ == "nav_msgs/Odometry"})
    runs = {ns: VehicleRun(ns) for ns in namespaces}
    handlers = {}
    for ns, run in runs.items():
        for topic, kind in (("odometry", "odom"), ("reference/nominal", "nominal"), ("reference", "shaped"),
                            ("wrench/true", "true"), ("wrench/estimate", "estimate"),
                            ("motor_speed/command", "command"), ("motor_speed/measured", "measured")):
            handlers[ns + "/" + topic] = (run, kind)
    info = {}
    for topic, typ, b in msgs:
        h = handlers.get(topic)
        if h is not None:
            run, kind = h
            if typ == _RAW[kind][0]:
                k, value = _RAW[kind][1](b)
                if value is not None:
                    getattr(run, kind).add(k, value)
        elif topic.endswith("/" + RUN_INFO) and typ == "std_msgs/String" and topic[:-len(RUN_INFO) - 1] in runs:
            import yaml
            (n,) = _U32.unpack_from(b, 0)
            info[topic[:-len(RUN_INFO) - 1]] = yaml.safe_load(bytes(b[4:4 + n]).decode()) or {}
        elif topic.endswith("/" + APPLIED) and typ == "aerial_phri/AppliedPush" and topic[:-len(APPLIED) - 1] in runs:
            runs[topic[:-len(APPLIED) - 1]].applied.append(_raw_applied(b))
        elif topic.endswith("/push") and typ == "aerial_phri/Push" and topic[:-len("/push")] in runs:
            _, sec, nsec = _STAMP.unpack_from(b, 0)
            (n,) = _U32.unpack_from(b, 12)
            frame = bytes(b[16:16 + n]).decode()
            v = struct.unpack_from("<10d", b, 16 + n)  # force, torque, point, duration
            runs[topic[:-len("/push")]].push_msgs.append((sec + 1e-9 * nsec, v[9], v[0:3], v[3:6], frame))
    for ns, run in runs.items():
        run.info = info.get(ns, {})
        run.finish()
    return runs, info


# --- CSV ------------------------------------------------------------------------------------------
def write_csv(run, path):
    """One row per state; every column name carries its unit."""
    rows = run.rows()
    n_rot = max((len(r["cmd"]) for r in rows if r["cmd"]), default=0)
    head = ["t [s]"] + ["%s [m]" % c for c in ("x", "y", "z", "x_nom", "y_nom", "z_nom", "x_ref", "y_ref", "z_ref")]
    head += ["%s [rad]" % c for c in ("roll", "pitch", "yaw", "roll_nom", "pitch_nom", "yaw_nom",
                                      "roll_ref", "pitch_ref", "yaw_ref", "att_err")]
    head += ["%s [m/s]" % c for c in ("vx_W", "vy_W", "vz_W")] + ["%s [rad/s]" % c for c in ("wx_B", "wy_B", "wz_B")]
    head += ["%s [N]" % c for c in ("fx_B", "fy_B", "fz_B")] + ["%s [N m]" % c for c in ("tx_B", "ty_B", "tz_B")]
    head += ["%s [N]" % c for c in ("fx_B_est", "fy_B_est", "fz_B_est")]
    head += ["%s [N m]" % c for c in ("tx_B_est", "ty_B_est", "tz_B_est")]
    head += ["omega_cmd_%d [rad/s]" % i for i in range(n_rot)] + ["omega_meas_%d [rad/s]" % i for i in range(n_rot)]
    import numpy as np
    a = _series(run)
    t = a["t"].reshape(-1, 1)
    cols = np.hstack([a["p"], a["nom_p"], a["shp_p"], a["rpy"], a["nom_rpy"], a["shp_rpy"], a["ang_nom"].reshape(-1, 1),
                      a["v_W"], a["w_B"], a["true"], a["est"], a["cmd"][:, :n_rot], a["meas"][:, :n_rot]])
    with open(path, "w", newline="") as f:
        f.write(",".join(head) + "\n")
        np.savetxt(f, np.hstack([t, cols]), fmt=["%.4f"] + ["%.6g"] * cols.shape[1], delimiter=",")
    return path


# --- figures --------------------------------------------------------------------------------------
XYZ_COLORS = ["tab:red", "tab:blue", "tab:green"]  # the thesis's colours: x/roll red, y/pitch blue, z/yaw green


def _pyplot():
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    return plt


# Each line is drawn with at most MAX_POINTS points: above that, as the min/max envelope of equal
# bins of states (no peak is lost; a 500 Hz, 40 s run has 20 000 states, far more than the pixels).
MAX_POINTS = 4000


def _env(t, y):
    import numpy as np
    n = len(t)
    if n <= MAX_POINTS:
        return t, y
    k = int(math.ceil(2.0 * n / MAX_POINTS))
    m = (n // k) * k
    yb = y[:m].reshape(-1, k)
    tb = t[:m].reshape(-1, k)
    t2 = np.repeat(tb[:, 0], 2)
    t2[1::2] = tb[:, -1]
    y2 = np.column_stack([yb.min(axis=1), yb.max(axis=1)]).ravel()
    return np.concatenate([t2, t[m:]]), np.concatenate([y2, y[m:]])


def _np_rpy(q):
    """Z-Y-X roll, pitch, yaw of quaternions (N, 4: x, y, z, w) (quat_to_rpy, vectorised)."""
    import numpy as np
    x, y, z, w = q.T
    return np.column_stack([np.arctan2(2 * (w * x + y * z), 1 - 2 * (x * x + y * y)),
                            np.arcsin(np.clip(2 * (w * y - z * x), -1.0, 1.0)),
                            np.arctan2(2 * (w * z + x * y), 1 - 2 * (y * y + z * z))])


def _np_rotate(q, v, inverse=False):
    """R(q) v (or R(q)^T v) row by row: v' = v + 2 u x (u x v + w v), u the vector part."""
    import numpy as np
    u = -q[:, :3] if inverse else q[:, :3]
    w = q[:, 3:4]
    t = np.cross(u, v) + w * v
    return v + 2 * np.cross(u, t)


def _np_attitude_error(q_ref, q):
    """Rotation vectors of R_ref^T R (attitude_error, vectorised), rad."""
    import numpy as np
    u1, w1 = -q_ref[:, :3], q_ref[:, 3:4]
    u2, w2 = q[:, :3], q[:, 3:4]
    ev = w1 * u2 + w2 * u1 + np.cross(u1, u2)
    ew = w1[:, 0] * w2[:, 0] - np.sum(u1 * u2, axis=1)
    sign = np.where(ew < 0, -1.0, 1.0)
    ev, ew = ev * sign[:, None], ew * sign
    sn = np.linalg.norm(ev, axis=1)
    ang = 2 * np.arctan2(sn, ew)
    scale = np.where(sn > 1e-12, ang / np.maximum(sn, 1e-300), 0.0)
    return ev * scale[:, None]


def _series(run):
    """The run as numpy arrays (one row per state), cached."""
    import numpy as np
    if getattr(run, "_arrays", None) is not None:
        return run._arrays
    rows = run.rows()
    a = dict(t=np.array([r["t"] for r in rows]))
    a["p"] = np.array([r["p"] for r in rows]).reshape(-1, 3)
    q = np.array([r["q"] for r in rows]).reshape(-1, 4)
    a["nom_p"] = np.array([r["nom"][0] for r in rows]).reshape(-1, 3)
    q_nom = np.array([r["nom"][1] for r in rows]).reshape(-1, 4)
    a["shp_p"] = np.array([r["shp"][0] for r in rows]).reshape(-1, 3)
    q_shp = np.array([r["shp"][1] for r in rows]).reshape(-1, 4)
    a["rpy"], a["nom_rpy"], a["shp_rpy"] = _np_rpy(q), _np_rpy(q_nom), _np_rpy(q_shp)
    a["v_W"] = _np_rotate(q, np.array([r["v_B"] for r in rows]).reshape(-1, 3))  # twist is in the body frame
    a["w_B"] = np.array([r["w_B"] for r in rows]).reshape(-1, 3)
    a["v_ref"] = np.array([r["shp"][2] for r in rows]).reshape(-1, 3)
    a["w_ref_B"] = _np_rotate(q_shp, np.array([r["shp"][3] for r in rows]).reshape(-1, 3), inverse=True)
    a["e_R"] = _np_attitude_error(q_shp, q)
    a["ang_nom"] = 2 * np.arccos(np.minimum(1.0, np.abs(np.sum(q * q_nom, axis=1))))
    a["true"] = np.array([r["true"] for r in rows]).reshape(-1, 6)
    a["est"] = np.array([r["est"] for r in rows]).reshape(-1, 6)
    n_rot = max((len(r["cmd"]) for r in rows if r["cmd"]), default=0)
    pad = lambda v: (list(v) + [math.nan] * n_rot)[:n_rot] if v else [math.nan] * n_rot  # noqa: E731
    a["cmd"] = np.array([pad(r["cmd"]) for r in rows]).reshape(len(rows), n_rot)
    a["meas"] = np.array([pad(r["meas"]) for r in rows]).reshape(len(rows), n_rot)
    run._arrays = a
    return a


def _mark_pushes(ax, spans, label=True):
    for i, (a, b, what) in enumerate(spans):
        name = "wrench/true non-zero" if what == "wrench/true" else "push"
        ax.axvspan(a, b, color="0.85", alpha=0.6, lw=0, label=name if (label and i == 0) else None, zorder=0)


def _describe(fig, path):
    """The manifest entry of a saved figure: its title and each axis's title, labels and legend."""
    axes = []
    for a in fig.axes:
        leg = a.get_legend()
        axes.append(dict(title=a.get_title(), xlabel=a.get_xlabel(), ylabel=a.get_ylabel(),
                         legend=[t.get_text() for t in leg.get_texts()] if leg else [],
                         lines=len(a.get_lines())))
    return dict(file=os.path.abspath(path), title=fig._suptitle.get_text() if fig._suptitle else "", axes=axes)


def _finish(fig, ax_list, path, title, dpi):
    for a in ax_list:
        a.grid(True, alpha=0.3)
        if a.get_legend_handles_labels()[0]:
            a.legend(loc="upper right", fontsize=7, ncol=4, framealpha=0.8)
    fig.suptitle(title)
    fig.tight_layout()
    fig.savefig(path, dpi=dpi)
    entry = _describe(fig, path)
    _pyplot().close(fig)
    return entry


def plot_tracking(run, path, title, dpi=90):
    """Rajappa's thesis Fig. 5.12/5.13 (a)-(f): position, orientation (with references), linear
    and angular velocity, position error (mm) and orientation error (mrad)."""
    import numpy as np
    plt = _pyplot()
    a = _series(run)
    t = a["t"]
    spans = run.push_spans()
    shaped = run.has_shaped()
    fig, axs = plt.subplots(3, 2, figsize=(13, 10), sharex=True)
    (a_p, a_o), (a_v, a_w), (a_ep, a_eo) = axs
    for k, n in enumerate("xyz"):
        c = XYZ_COLORS[k]
        a_p.plot(*_env(t, a["p"][:, k]), color=c, label=n)
        a_p.plot(*_env(t, a["nom_p"][:, k]), "--", color=c, lw=0.9, label=n + " nominal ref")
        if shaped:
            a_p.plot(*_env(t, a["shp_p"][:, k]), ":", color=c, lw=1.2, label=n + " shaped ref")
    a_p.set_title("(a) position and reference")
    a_p.set_ylabel("position, world [m]")
    for k, n in enumerate(["roll", "pitch", "yaw"]):
        c = XYZ_COLORS[k]
        a_o.plot(*_env(t, a["rpy"][:, k]), color=c, label=n)
        a_o.plot(*_env(t, a["nom_rpy"][:, k]), "--", color=c, lw=0.9, label=n + " nominal ref")
        if shaped:
            a_o.plot(*_env(t, a["shp_rpy"][:, k]), ":", color=c, lw=1.2, label=n + " shaped ref")
    a_o.set_title("(b) orientation (Z-Y-X) and reference")
    a_o.set_ylabel("angle [rad]")
    for k, n in enumerate("xyz"):
        c = XYZ_COLORS[k]
        a_v.plot(*_env(t, a["v_W"][:, k]), color=c, label="v" + n)
        a_v.plot(*_env(t, a["v_ref"][:, k]), "--", color=c, lw=0.9, label="v%s ref" % n)
        a_w.plot(*_env(t, a["w_B"][:, k]), color=c, label="w" + n)
        a_w.plot(*_env(t, a["w_ref_B"][:, k]), "--", color=c, lw=0.9, label="w%s ref" % n)
    a_v.set_title("(c) linear velocity, world")
    a_v.set_ylabel("velocity [m/s]")
    a_w.set_title("(d) angular velocity, body")
    a_w.set_ylabel("angular velocity [rad/s]")
    # Errors against the reference the controller flies (the shaped one with an admittance).
    e_p = 1000 * (a["p"] - a["shp_p"])
    for k, n in enumerate("xyz"):
        a_ep.plot(*_env(t, e_p[:, k]), color=XYZ_COLORS[k], lw=0.9, label="e_" + n)
    a_ep.plot(*_env(t, np.linalg.norm(e_p, axis=1)), color="k", lw=0.9, label="|e_p|")
    if shaped:
        a_ep.plot(*_env(t, 1000 * np.linalg.norm(a["p"] - a["nom_p"], axis=1)), color="0.5", ls="--", lw=0.9,
                  label="|p - p_nominal|")
    a_ep.set_title("(e) position error" + (" (to the shaped reference)" if shaped else ""))
    a_ep.set_ylabel("position error [mm]")
    e_R = 1000 * a["e_R"]
    for k, n in enumerate(["roll", "pitch", "yaw"]):
        a_eo.plot(*_env(t, e_R[:, k]), color=XYZ_COLORS[k], lw=0.9, label="e_" + n)
    a_eo.plot(*_env(t, np.linalg.norm(e_R, axis=1)), color="k", lw=0.9, label="|e_R| geodesic")
    if shaped:
        a_eo.plot(*_env(t, 1000 * a["ang_nom"]), color="0.5", ls="--", lw=0.9, label="angle to nominal")
    a_eo.set_title("(f) orientation error, log(R_ref^T R)")
    a_eo.set_ylabel("orientation error [mrad]")
    for ax in axs.flat:
        _mark_pushes(ax, spans, label=ax in (a_p, a_ep))
    for ax in axs[-1]:
        ax.set_xlabel("sim time [s]")
    return _finish(fig, list(axs.flat), path, title, dpi)


def plot_rotors(run, path, title, dpi=90):
    """Rajappa's thesis Fig. 5.14: rotor speeds (commanded solid, measured dashed) with their
    limits from the URDF."""
    import numpy as np
    plt = _pyplot()
    a = _series(run)
    t = a["t"]
    fig, ax = plt.subplots(1, 1, figsize=(13, 4.5))
    colors = ["tab:red", "tab:blue", "tab:green", "tab:cyan", "tab:purple", "tab:olive", "tab:orange", "tab:brown"]
    for i in range(a["cmd"].shape[1]):
        c = colors[i % len(colors)]
        ax.plot(*_env(t, a["cmd"][:, i]), color=c, lw=0.8, label="rotor %d command" % i)
        if np.isfinite(a["meas"][:, i]).any():
            ax.plot(*_env(t, a["meas"][:, i]), "--", color=c, lw=0.6, label="rotor %d measured" % i)
    lim = run.rotor_limits()
    if lim:
        for v, name in zip(lim, ("min", "max")):
            ax.axhline(v, color="k", ls="-.", lw=1.0, label="omega_%s %.0f rad/s (URDF)" % (name, v))
        ax.set_title("rotor speeds and their limits")
    else:
        ax.set_title("rotor speeds (limits unknown: no URDF in the bag, give --urdf)")
    _mark_pushes(ax, run.push_spans())
    ax.set_ylabel("rotor speed [rad/s]")
    ax.set_xlabel("sim time [s]")
    return _finish(fig, [ax], path, title, dpi)


def plot_wrench(run, path, title, dpi=90):
    """Estimated vs true external wrench on the vehicle (body, at the CoM): force and torque on
    their own axes."""
    plt = _pyplot()
    a = _series(run)
    t = a["t"]
    est = run.has_estimate()
    fig, (a_f, a_t) = plt.subplots(2, 1, figsize=(13, 7), sharex=True)
    for k, n in enumerate("xyz"):
        c = XYZ_COLORS[k]
        a_f.plot(*_env(t, a["true"][:, k]), color=c, lw=1.0, label="f%s true" % n)
        a_t.plot(*_env(t, a["true"][:, 3 + k]), color=c, lw=1.0, label="tau%s true" % n)
        if est:
            a_f.plot(*_env(t, a["est"][:, k]), "--", color=c, lw=0.8, label="f%s estimate" % n)
            a_t.plot(*_env(t, a["est"][:, 3 + k]), "--", color=c, lw=0.8, label="tau%s estimate" % n)
    a_f.set_title("external force on the vehicle, body frame (wrench/true solid%s)" %
                  (", wrench/estimate dashed" if est else "; no estimate recorded"))
    a_f.set_ylabel("force [N]")
    a_t.set_title("external torque on the vehicle about the CoM, body frame")
    a_t.set_ylabel("torque [N m]")
    a_t.set_xlabel("sim time [s]")
    # Ground contact at take-off (tens of N) would flatten the pushes: the axes' ranges come from
    # the states after settle_after (the report's; its take-off is over), the title says so.
    settle = run.info.get("settle_after")
    if settle is not None and t.size and t[-1] > float(settle):
        import numpy as np
        late = t >= float(settle)
        for ax, cols in ((a_f, slice(0, 3)), (a_t, slice(3, 6))):
            vals = [a["true"][late, cols]] + ([a["est"][late, cols]] if est else [])
            lo = min(float(np.nanmin(v)) for v in vals)
            hi = max(float(np.nanmax(v)) for v in vals)
            pad = max(0.1 * (hi - lo), 1e-3)
            ax.set_ylim(lo - pad, hi + pad)
        a_f.set_title(a_f.get_title() + "; range of t >= %.0f s" % float(settle))
    spans = run.push_spans()
    _mark_pushes(a_f, spans)
    _mark_pushes(a_t, spans, label=False)
    return _finish(fig, [a_f, a_t], path, title, dpi)


def write_figures(run, out_dir, name, title, dpi=90):
    """Writes <name>.png (tracking, Fig. 5.12 style), <name>_rotors.png, <name>_wrench.png and
    <name>.csv into out_dir; returns the manifest {figures: [...], csv: path}. The CSV (a million
    formatted numbers for a 40 s run) is written by a forked process while the figures are drawn."""
    import multiprocessing
    os.makedirs(out_dir, exist_ok=True)
    csv_path = os.path.join(out_dir, name + ".csv")
    _series(run)  # before the fork: both processes use it
    writer = None
    if "fork" in multiprocessing.get_all_start_methods():
        writer = multiprocessing.get_context("fork").Process(target=write_csv, args=(run, csv_path))
        writer.start()
    figs = [plot_tracking(run, os.path.join(out_dir, name + ".png"), title + ": tracking", dpi),
            plot_rotors(run, os.path.join(out_dir, name + "_rotors.png"), title + ": rotor speeds", dpi),
            plot_wrench(run, os.path.join(out_dir, name + "_wrench.png"), title + ": external wrench", dpi)]
    if writer is not None:
        writer.join()
    if writer is None or writer.exitcode != 0:
        write_csv(run, csv_path)
    return dict(namespace=run.ns, figures=figs, csv=os.path.abspath(csv_path), states=len(run.rows()))


def write_manifest(entries, path):
    with open(path, "w") as f:
        json.dump(dict(runs=entries), f, indent=1)
    return os.path.abspath(path)
