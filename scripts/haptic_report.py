"""The haptic part of the scenario report (scripts/scenario_report.py, haptic.launch): from the
recorded bag, per component of the wrench, what the hand felt (`hand/wrench`, the wrench the
simulator's grip exerts on the hand, world, at the handle point) against what the virtual
environment asked for (`haptic/wrench_desired`, same point, frame of its header), both stamped
t_k, over the hold window; the error against the 10 % budget; and the stability of the rendering
and of the release.

The 10 % budget (docs/haptics.md, the same rule as test/ros/haptic/haptic_test.py) is **per
component**, each measured against the size of the whole desired force or couple: a force
component may be off by 10 % of |F_d| (the norm of the mean desired force over the window), a
couple component by 10 % of max(|M_d|, |P| |F_d|) (P the handle point: the couple the hand would
feel if the lever torque were not rendered). Only the components the vehicle renders
(`haptic/rendered_mask`) are scored; a quadrotor is compared in its body frame, where the mask is
defined (world otherwise).

Stability: over the hold window, the felt force's ripple (standard deviation per component) and
whether it grows (the standard deviation over the window's second half, each half about its own
mean so that a slow drift is not counted, against the first half's: growing when above 1.5 x +
max(5 mN, 1 % of |F_d|), couples max(0.5 mN m, 1 % of the couple budget's base)); the largest tilt while rendering; after the release
(when the run goes on for it) the largest displacement from the release point and the mean speed
over the run's last second (at rest below 0.05 m/s)."""
import math
import struct

import aerial_phri_plots as plots

NAMES = ("f_x", "f_y", "f_z", "m_x", "m_y", "m_z")
TOPICS = ["hand/wrench", "haptic/wrench_desired", "haptic/rendered_mask", "hand/pose"]
_U32 = struct.Struct("<I")


def _wrench(b):
    """(stamp ns, frame, 6 values) of a serialised geometry_msgs/WrenchStamped."""
    stamp, w = plots._raw_wrench(b)
    (n,) = _U32.unpack_from(b, 12)
    return stamp, bytes(b[16:16 + n]).decode(), w


def read(bag_path, ns):
    """{hand: {stamp_ns: (frame, w)}, desired: {...}, odom: {stamp_ns: (p, q, v_body, w_body)},
    mask: dict or None} of namespace ns."""
    import yaml
    hand, desired, odom, mask = {}, {}, {}, None
    topics = {ns + "/hand/wrench": hand, ns + "/haptic/wrench_desired": desired}
    for topic, typ, b in plots.iter_bag_messages(bag_path, list(topics) + [ns + "/odometry",
                                                                          ns + "/haptic/rendered_mask"]):
        if topic in topics and typ == "geometry_msgs/WrenchStamped":
            k, frame, w = _wrench(b)
            topics[topic][k] = (frame, w)
        elif topic == ns + "/odometry" and typ == "nav_msgs/Odometry":
            k, value = plots._raw_odometry(b)
            odom[k] = value
        elif topic == ns + "/haptic/rendered_mask" and typ == "std_msgs/String":
            (n,) = _U32.unpack_from(b, 0)
            mask = yaml.safe_load(bytes(b[4:4 + n]).decode())
    return dict(hand=hand, desired=desired, odom=odom, mask=mask)


def _norm(v):
    return math.sqrt(sum(a * a for a in v))


def _std(xs):
    if not xs:
        return 0.0
    m = sum(xs) / len(xs)
    return math.sqrt(sum((x - m) ** 2 for x in xs) / len(xs))


def _tilt(q):
    bz = plots.rotate(q, (0.0, 0.0, 1.0))
    return math.acos(max(-1.0, min(1.0, bz[2])))


def figures(data, window, handle_point, haptic_start, release, end):
    """The report's figures (a dict, written to the _report.json) of one run."""
    hand, desired, odom, mask = data["hand"], data["desired"], data["odom"], data["mask"]
    if not mask:
        mask = {n: True for n in NAMES}
    rendered = [bool(mask.get(n, True)) for n in NAMES]
    body = not all(rendered)  # a quadrotor: its mask is defined in its body frame
    t0, t1 = window
    keys = [k for k in sorted(desired) if k in hand and k in odom and t0 <= k * 1e-9 <= t1]
    out = dict(window_s=[t0, t1], frame="body" if body else "world", states=len(keys), mask=mask,
               rule="per component: a force component within 10 % of |F_desired|, a couple component within "
                    "10 % of max(|M_desired|, |P| |F_desired|); only rendered components are scored")
    if not keys:
        out["error"] = "no stamp in [%.2f, %.2f] s has both hand/wrench and haptic/wrench_desired" % (t0, t1)
        return out

    def in_frame(store, k):
        frame, w = store[k]
        if frame != "world":
            return None
        if not body:
            return list(w)
        q = odom[k][1]
        return list(plots.rotate_inv(q, w[:3])) + list(plots.rotate_inv(q, w[3:]))

    felt = [in_frame(hand, k) for k in keys]
    want = [in_frame(desired, k) for k in keys]
    foreign = sum(1 for a, b in zip(felt, want) if a is None or b is None)
    pairs = [(a, b) for a, b in zip(felt, want) if a is not None and b is not None]
    if not pairs:
        out["error"] = "hand/wrench or haptic/wrench_desired not in frame world"
        return out
    n = len(pairs)
    f_mean = [sum(a[i] for a, _ in pairs) / n for i in range(6)]
    d_mean = [sum(b[i] for _, b in pairs) / n for i in range(6)]
    F_d, M_d = _norm(d_mean[:3]), _norm(d_mean[3:])
    budget_f = 0.10 * F_d
    budget_m = 0.10 * max(M_d, _norm(handle_point) * F_d)
    half = n // 2
    comps = {}
    for i, name in enumerate(NAMES):
        series = [a[i] for a, _ in pairs]
        ripple = math.sqrt(sum((x - f_mean[i]) ** 2 for x in series) / n)
        first, second = _std(series[:half]), _std(series[half:])  # each about its own mean: a drift is no growth
        budget = budget_f if i < 3 else budget_m
        floor = max(0.005 if i < 3 else 0.0005, 0.1 * budget)  # noise floor: 1 % of |F_d| (|M_d|)
        err = f_mean[i] - d_mean[i]
        comps[name] = dict(rendered=rendered[i], felt=f_mean[i], desired=d_mean[i], error=err, budget=budget,
                           share_of_budget=abs(err) / budget if budget > 0 else 0.0,
                           within=(abs(err) <= budget) if rendered[i] else None,
                           ripple=ripple, ripple_first_half=first, ripple_second_half=second,
                           growing=second > 1.5 * first + floor)
    out.update(components=comps, desired_force_norm=F_d, desired_couple_norm=M_d, budget_force=budget_f,
               budget_couple=budget_m, foreign_frames=foreign,
               within_budget=all(c["within"] for c in comps.values() if c["rendered"]))
    # Stability of the vehicle: tilt while rendering, and the release.
    stamps = sorted(odom)
    rendering = [odom[k] for k in stamps if haptic_start <= k * 1e-9 <= min(release, end)]
    stab = dict(max_tilt_rendering_rad=max((_tilt(o[1]) for o in rendering), default=0.0),
                growing=[nm for nm, c in comps.items() if c["rendered"] and c["growing"]])
    after = [odom[k] for k in stamps if release <= k * 1e-9 <= end]
    if after and stamps[-1] * 1e-9 >= release + 2.0:
        p0 = after[0][0]
        last = [odom[k] for k in stamps if k * 1e-9 >= stamps[-1] * 1e-9 - 1.0]
        # Odometry twist is in the body frame: its norm is the speed either way.
        stab.update(release_s=release, max_displacement_after_release_m=max(math.dist(o[0], p0) for o in after),
                    max_tilt_after_release_rad=max(_tilt(o[1]) for o in after),
                    mean_speed_last_second_mps=sum(_norm(o[2]) for o in last) / len(last))
        stab["at_rest"] = stab["mean_speed_last_second_mps"] < 0.05
    stab["stable"] = (not stab["growing"] and stab["max_tilt_rendering_rad"] < 0.3 and
                      stab.get("max_tilt_after_release_rad", 0.0) < 0.3 and stab.get("at_rest", True))
    out["stability"] = stab
    return out


def print_figures(h):
    print("  haptic rendering, mean over [%.2f, %.2f] s (%d states), %s frame; budget %s" %
          (h["window_s"][0], h["window_s"][1], h["states"], h["frame"], h["rule"]))
    if "error" in h:
        print("    no figures: %s" % h["error"])
        return
    print("    |F_desired| %.4f N -> force budget +-%.4f N; couple budget +-%.5f N m" %
          (h["desired_force_norm"], h["budget_force"], h["budget_couple"]))
    for name in NAMES:
        c = h["components"][name]
        unit = "N" if name.startswith("f") else "N m"
        if not c["rendered"]:
            print("    %s: felt %+.4f %s, desired %+.4f (not rendered: not scored)" % (name, c["felt"], unit,
                                                                                      c["desired"]))
            continue
        print("    %s: felt (hand/wrench) %+.4f %s, desired %+.4f, steady-state error %+.4f (%.0f %% of its "
              "budget: %s); ripple %.4f%s" %
              (name, c["felt"], unit, c["desired"], c["error"], 100 * c["share_of_budget"],
               "within" if c["within"] else "OUTSIDE", c["ripple"], ", GROWING" if c["growing"] else ""))
    s = h["stability"]
    line = "    stability: %s; max tilt while rendering %.3f rad" % ("stable" if s["stable"] else "NOT STABLE",
                                                                   s["max_tilt_rendering_rad"])
    if "max_displacement_after_release_m" in s:
        line += ("; released at %.1f s: moved %.1f mm at most, tilt %.3f rad, mean speed over the last 1 s "
                 "%.3f m/s (%s)" % (s["release_s"], 1000 * s["max_displacement_after_release_m"],
                                    s["max_tilt_after_release_rad"], s["mean_speed_last_second_mps"],
                                    "at rest" if s["at_rest"] else "moving"))
    if s["growing"]:
        line += "; growing: " + ", ".join(s["growing"])
    print(line)
    print("    every rendered component within its 10 %% budget: %s" % ("yes" if h["within_budget"] else "NO"))


def plot(data, h, path, title, t_from, dpi=90):
    """<name>_haptic.png: felt vs desired per component over time, the hold window shaded."""
    plt = plots._pyplot()
    hand, desired = data["hand"], data["desired"]
    keys = [k for k in sorted(desired) if k in hand and k * 1e-9 >= t_from]
    t = [k * 1e-9 for k in keys]
    fig, axes = plt.subplots(3, 2, figsize=(11, 7.5), sharex=True)
    for i, name in enumerate(NAMES):
        ax = axes[i % 3][i // 3]
        ax.plot(t, [hand[k][1][i] for k in keys], color="tab:red", lw=1.0, label="felt (hand/wrench)")
        ax.plot(t, [desired[k][1][i] for k in keys], color="tab:blue", lw=1.0, ls="--",
                label="desired (haptic/wrench_desired)")
        ax.axvspan(h["window_s"][0], h["window_s"][1], color="0.85", alpha=0.6, lw=0)
        rendered = h.get("mask", {}).get(name, True)
        ax.set_title(name + ("" if rendered else " (not rendered)"), fontsize=9)
        ax.set_ylabel("N" if i < 3 else "N m")
    for ax in axes[-1]:
        ax.set_xlabel("t (s, sim)")
    return plots._finish(fig, [a for row in axes for a in row], path,
                         title + ": haptic rendering, world frame (hold window shaded)", dpi)
