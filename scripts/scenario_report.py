#!/usr/bin/python3
"""Records a lockstep scenario with the C++ lockstep_recorder and, once its bag is closed, prints
what happened and writes the plots (scripts/aerial_phri_plots.py, the code of scripts/plot_run).

Per vehicle namespace it loads `aerial_phri/lockstep_recorder` as `<ns>/recorder` into the
simulator's nodelet manager (~manager), an optional lockstep participant (flight.launch
recorder:=true) that writes odometry, references, wrenches, rotor speeds and pushes to
<output_dir>/<ns>_<title>.bag and closes it at ~duration (its stop_after). Nothing Python is in
the loop, so the run goes at full lockstep speed and loses nothing. The recorder is loaded only
once the scripted person (a publisher on <ns>/push, when ~pushes is not empty) is up: the
simulator does not step before every participant is connected, so every push is sent before the
run starts however fast it then goes (~await_push: true to wait for it without ~pushes). Then
it reads the bag (every topic joined to the odometry by
its header stamp, the lockstep contract; the run info, URDF, pushes and stiffness, it published
latched on <ns>/run_info and the recorder wrote to the bag too), prints the report, writes
<ns>_<title>.{csv,png,_rotors.png,_wrench.png,_report.json} and ends the launch (~end_launch:
true; the launch files set it, not `required`, so a successful run ends quietly).

Parameters: ~namespaces (list, e.g. [hex]), ~duration (s, sim time), ~settle_after (s: errors
are scored from then on), ~output_dir (relative: to the directory roslaunch was started from; the
printed paths are absolute), ~title, ~pushes (the push_script list, to score each push),
~admittance (optional: the admittance YAML, for its stiffness K), ~compliant (bool, how the run
was flown; printed), ~manager (the simulator's nodelet manager, default /flight_manager),
~await_push (default: ~pushes not empty; wait up to 30 s wall for a publisher on <ns>/push),
~urdf (the vehicle's URDF, default <ns>/controller/urdf), ~wall_timeout (s, default 600: give up
waiting for the bag).

Per push it prints the peak deviation from the nominal reference and the recovery and, near the
end of the push (its last 0.5 s), the estimated vs the true wrench (body) and the displacement of
the vehicle and of the shaped reference from the nominal one vs F/K (translation; F the true force
in world) and tau/K (rotation angle; tau the true body torque)."""
import json
import math
import os
import signal
import subprocess
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))  # aerial_phri_plots next to this script
import aerial_phri_plots as plots  # noqa: E402
import haptic_report  # noqa: E402

import rospy  # noqa: E402
import yaml  # noqa: E402
from std_msgs.msg import String  # noqa: E402


def mean(vectors):
    vectors = list(vectors)
    return [sum(v[i] for v in vectors) / len(vectors) for i in range(len(vectors[0]))] if vectors else None


def fmt(v, digits=3):
    return "[" + ", ".join(("%." + str(digits) + "f") % x for x in v) + "]"


def summarize(run, settle, pushes, title, stiffness, mode):
    """Prints the report of one vehicle; returns its figures as a dict (the _report.json)."""
    rows = run.rows()
    if not rows:
        print("[%s] no odometry in the bag" % run.ns)
        return None
    for r in rows:
        r["e_p"] = math.dist(r["p"], r["nom"][0])  # from the nominal reference
        r["e_R"] = plots.quat_angle(r["q"], r["nom"][1])
        r["e_ctrl"] = math.dist(r["p"], r["shp"][0])  # tracking of what the controller flies
    scored = [r for r in rows if r["t"] >= settle]
    out = dict(namespace=run.ns, title=title, mode=mode, sim_time=rows[-1]["t"], states=len(rows), pushes=[])
    print("\n=== %s: %s (%.1f s of sim time, %d states)%s ===" %
          (run.ns, title, rows[-1]["t"], len(rows), " [%s]" % mode if mode else ""))
    if scored:
        rms = math.sqrt(sum(r["e_p"] ** 2 for r in scored) / len(scored))
        att = math.sqrt(sum(r["e_R"] ** 2 for r in scored) / len(scored))
        e_max, att_max = max(r["e_p"] for r in scored), max(r["e_R"] for r in scored)
        print("  deviation from the nominal reference from t = %.0f s: position RMS %.1f mm, max %.1f mm;"
              " attitude (geodesic) RMS %.4f rad, max %.4f rad" % (settle, 1000 * rms, 1000 * e_max, att, att_max))
        trk = math.sqrt(sum(r["e_ctrl"] ** 2 for r in scored) / len(scored))
        print("  tracking of the flown reference: position RMS %.1f mm" % (1000 * trk))
        out.update(settle_after=settle, position_rms_m=rms, position_max_m=e_max, attitude_rms_rad=att,
                   attitude_max_rad=att_max, tracking_rms_m=trk)
    have_est = run.has_estimate()
    starts = sorted(float(p["t"]) for p in pushes)
    for p in pushes:
        t0, dur = float(p["t"]), float(p.get("duration", 0.0))
        # Scored until 5 s after release or the next push, whichever comes first.
        t_end = min([t0 + dur + 5.0] + [t for t in starts if t > t0])
        window = [r for r in rows if t0 <= r["t"] <= t_end]
        if not window:
            continue
        peak = max(window, key=lambda r: r["e_p"])
        peak_att = max(window, key=lambda r: r["e_R"])
        late = [r["t"] for r in window if r["t"] > t0 + dur and r["e_p"] >= 0.01]
        recovery = ("back within 1 cm %.2f s after release" % (late[-1] - t0 - dur)) if late else \
            "within 1 cm at release"
        if late and late[-1] >= t_end - 0.01:
            recovery = "not back within 1 cm by t = %.1f s" % t_end
        what = []
        if any(p.get("force", [0, 0, 0])):
            what.append("force %s N at %s m" % (p.get("force"), p.get("point", [0, 0, 0])))
        if any(p.get("torque", [0, 0, 0])):
            what.append("torque %s N m" % p.get("torque"))
        print("  push t=%.1f s for %.1f s, %s (%s): peak deviation %.1f mm, %.3f rad; %s"
              % (t0, dur, " + ".join(what) or "zero wrench", p.get("frame", "world"), 1000 * peak["e_p"],
                 peak_att["e_R"], recovery))
        entry = dict(t=t0, duration=dur, push=p, peak_deviation_m=peak["e_p"], peak_angle_rad=peak_att["e_R"],
                     recovery=recovery)
        out["pushes"].append(entry)
        near_end = [r for r in rows if t0 + dur - 0.5 <= r["t"] <= t0 + dur] if dur > 0 else []
        if not near_end:
            continue
        true_B = mean(r["true"] for r in near_end)
        force_W = mean(plots.rotate(r["q"], r["true"][:3]) for r in near_end)
        entry.update(true_wrench_B=true_B, true_force_W=force_W)
        if have_est:
            est_B = mean(r["est"] for r in near_end)
            entry["estimated_wrench_B"] = est_B
            print("    wrench (body, mean of the last 0.5 s): estimate force %s N torque %s N m; true force "
                  "%s N torque %s N m; error %.3f N, %.4f N m" %
                  (fmt(est_B[:3]), fmt(est_B[3:]), fmt(true_B[:3]), fmt(true_B[3:]),
                   math.dist(est_B[:3], true_B[:3]), math.dist(est_B[3:], true_B[3:])))
        else:
            print("    wrench (body, mean of the last 0.5 s): true force %s N torque %s N m (no estimate)" %
                  (fmt(true_B[:3]), fmt(true_B[3:])))
        d_veh = mean([r["p"][i] - r["nom"][0][i] for i in range(3)] for r in near_end)
        d_ref = mean([r["shp"][0][i] - r["nom"][0][i] for i in range(3)] for r in near_end)
        ang_veh = mean([r["e_R"]] for r in near_end)[0]
        ang_ref = mean([plots.quat_angle(r["shp"][1], r["nom"][1])] for r in near_end)[0]
        entry.update(displacement_vehicle_m=d_veh, displacement_reference_m=d_ref, rotation_vehicle_rad=ang_veh,
                     rotation_reference_rad=ang_ref)
        if stiffness:
            f_over_k = [force_W[i] / stiffness[i] if stiffness[i] > 0 else math.nan for i in range(3)]
            tau = true_B[3:]
            tau_over_k = math.sqrt(sum((tau[i] / stiffness[3 + i]) ** 2 for i in range(3)
                                       if stiffness[3 + i] > 0))
            entry.update(f_over_k_m=f_over_k, tau_over_k_rad=tau_over_k)
            print("    displacement from nominal: vehicle %s mm, shaped reference %s mm; F/K %s mm "
                  "(F = true force in world %s N)" %
                  (fmt([1000 * x for x in d_veh], 1), fmt([1000 * x for x in d_ref], 1),
                   fmt([1000 * x for x in f_over_k], 1), fmt(force_W, 2)))
            print("    rotation from nominal: vehicle %.4f rad, shaped reference %.4f rad; |tau/K| %.4f rad" %
                  (ang_veh, ang_ref, tau_over_k))
        else:
            print("    displacement from nominal: vehicle %s mm, rotation %.4f rad" %
                  (fmt([1000 * x for x in d_veh], 1), ang_veh))
    return out


def haptic_section(bag, ns, haptic, duration, out_dir, name, title):
    """Prints the haptic figures of one vehicle (scripts/haptic_report.py); returns them and the
    manifest entry of <name>_haptic.png (None without matplotlib)."""
    # A scripted hand lets go at its release_time; a person's (hand:=interactive) holds to the end.
    script = (rospy.get_param("~hand_script", {}) or {}) if haptic.get("hand", "scripted") == "scripted" else {}
    haptic_start = float(rospy.get_param("~haptic/haptic_start", rospy.get_param(ns + "/controller/haptic_start", 6.0)))
    release = float(script.get("release_time", duration))
    release = min(release, duration)
    # The hold: the last second before the hand lets go (the hand has stopped moving by then).
    window = (max(haptic_start, release - 1.0), release)
    handle = [float(x) for x in haptic.get("handle_point", [0.0, 0.0, 0.0])]
    data = haptic_report.read(bag, ns)
    h = haptic_report.figures(data, window, handle, haptic_start, release, duration)
    haptic_report.print_figures(h)
    try:
        fig = haptic_report.plot(data, h, os.path.join(out_dir, name + "_haptic.png"), "%s: %s" % (ns, title),
                                 max(0.0, haptic_start - 1.0))
    except ImportError:
        fig = None
    return h, fig


def absolute_output_dir(path):
    """A relative ~output_dir is relative to the caller's directory: roslaunch runs nodes in
    $ROS_HOME, but keeps the caller's $PWD in their environment."""
    path = os.path.expanduser(path)
    if os.path.isabs(path):
        return path
    return os.path.normpath(os.path.join(os.environ.get("PWD") or os.getcwd(), path))


def wait_for_publisher(topic, wall_timeout):
    """Blocks until `topic` has a publisher (the scripted person), at most wall_timeout s."""
    deadline = time.time() + wall_timeout
    while not rospy.is_shutdown() and time.time() < deadline:
        try:
            pubs = dict(rospy.get_published_topics())
        except Exception:  # master busy: ask again
            pubs = {}
        if topic in pubs:
            return True
        rospy.rostime.wallsleep(0.05)
    return False


END_LAUNCH = [False]  # ~end_launch, read at start (the master may be gone at the end)


def main():
    rospy.init_node("scenario_report")
    END_LAUNCH[0] = bool(rospy.get_param("~end_launch", False))
    # Relative names are relative to this node's namespace (ROS_NAMESPACE), as roslaunch resolves them.
    namespaces = [rospy.resolve_name(str(ns)).rstrip("/") for ns in rospy.get_param("~namespaces", ["hex"])]
    duration = float(rospy.get_param("~duration", 30.0))
    settle = float(rospy.get_param("~settle_after", 10.0))
    out_dir = absolute_output_dir(rospy.get_param("~output_dir", "output"))
    title = rospy.get_param("~title", "scenario")
    pushes = rospy.get_param("~pushes", [])
    adm = rospy.get_param("~admittance", {})
    stiffness = [float(x) for x in adm.get("stiffness", [])] if isinstance(adm, dict) else []
    stiffness = stiffness if len(stiffness) == 6 else None
    mode = ""
    if rospy.has_param("~compliant"):
        mode = "admittance compliant" if rospy.get_param("~compliant") else "admittance stiff"
    manager = rospy.resolve_name(rospy.get_param("~manager", "flight_manager"))
    await_push = bool(rospy.get_param("~await_push", bool(pushes)))
    wall_timeout = float(rospy.get_param("~wall_timeout", 600.0))
    # ~haptic (haptic.launch): {handle_point: [m, body], virtual_environment: bool}; with the
    # environment file's ~hand_script (its release_time ends the hold window) and ~haptic_start.
    haptic = rospy.get_param("~haptic", None)
    topics = list(plots.RECORDED_TOPICS) + (haptic_report.TOPICS if haptic else [])
    if not (math.isfinite(duration) and duration > 0):
        rospy.logfatal("scenario_report: `%s` must be > 0 s" % rospy.resolve_name("~duration"))
        sys.exit(2)
    try:
        os.makedirs(out_dir, exist_ok=True)
        if not os.access(out_dir, os.W_OK):
            raise OSError("not writable")
    except OSError as err:
        rospy.logfatal("scenario_report: `%s` = '%s' cannot hold the bag and the plots: %s" %
                       (rospy.resolve_name("~output_dir"), out_dir, err))
        sys.exit(2)
    name = {ns: "%s_%s" % (ns.strip("/"), title.replace(" ", "_")) for ns in namespaces}
    bags = {ns: os.path.join(out_dir, name[ns] + ".bag") for ns in namespaces}

    done = {}
    subs = [rospy.Subscriber(ns + "/recorder/done", String, lambda m, ns=ns: done.__setitem__(ns, m.data))
            for ns in namespaces]
    # The nodelet loader itself, not `rosrun` (a shell and a Python process more at start-up).
    import roslib.packages
    found = roslib.packages.find_node("nodelet", "nodelet")
    nodelet_bin = found[0] if found else "nodelet"
    loaders = []
    info_pubs = []
    for ns in namespaces:
        # The run info, latched: the recorder writes it to the bag, so plot_run needs nothing else.
        urdf_path = rospy.get_param("~urdf", rospy.get_param(ns + "/controller/urdf", ""))
        try:
            urdf_text = open(urdf_path).read() if urdf_path else ""
        except OSError:
            urdf_text = ""
        info = dict(urdf=urdf_path, urdf_text=urdf_text, title=title, mode=mode, settle_after=settle,
                    stiffness=stiffness)
        if pushes:  # else the plots shade where wrench/true is non-zero
            info["pushes"] = pushes
        info_pubs.append(rospy.Publisher(ns + "/" + plots.RUN_INFO, String, queue_size=1, latch=True))
        info_pubs[-1].publish(String(data=yaml.safe_dump(info, sort_keys=False)))
        if await_push and not wait_for_publisher(ns + "/push", 30.0):
            rospy.logwarn("scenario_report: nobody publishes %s/push after 30 s wall: recording without the "
                          "scripted pushes" % ns)
        rospy.set_param(ns + "/recorder", dict(bag=bags[ns], topics=topics, stop_after=duration))
        # The recorder's loader (nodelet load) lives as long as this report; the simulator, which
        # awaits every declared participant before its first step, starts once it is connected.
        # With this node's global remappings (an own session's <ns>/clock): the loader follows the
        # same sim time as the manager it loads into.
        remaps = ["%s:=%s" % (k, v) for k, v in rospy.names.get_resolved_mappings().items()
                  if k.startswith("/")]
        loaders.append(subprocess.Popen([nodelet_bin, "load", "aerial_phri/lockstep_recorder", manager,
                                         "__name:=recorder", "__ns:=" + ns] + remaps))
    wall0 = time.time()
    try:  # while the run goes: the plotting libraries take a second or two to import
        import numpy  # noqa: F401
        plots._pyplot()
    except ImportError:
        pass
    while not rospy.is_shutdown() and len(done) < len(namespaces) and time.time() - wall0 < wall_timeout:
        if any(p.poll() is not None for p in loaders):
            break
        rospy.rostime.wallsleep(0.05)
    run_wall = time.time() - wall0
    ok = len(done) == len(namespaces)
    if not ok:
        print("[scenario_report] no complete bag (recorder/done) for %s after %.0f s wall" %
              (", ".join(ns for ns in namespaces if ns not in done), run_wall))
    entries = []
    for ns in namespaces if ok else []:
        runs, _ = plots.read_bag(done[ns], [ns])
        run = runs[ns]
        summary = summarize(run, settle, pushes, title, stiffness, mode)
        if summary is None:
            ok = False
            continue
        try:
            manifest = plots.write_figures(run, out_dir, name[ns], "%s: %s%s" % (ns, title, " [%s]" % mode if mode else ""))
        except ImportError:
            manifest = dict(figures=[], csv=None)
            print("  (matplotlib missing: no plot)")
        if haptic:
            h, fig = haptic_section(done[ns], ns, haptic, duration, out_dir, name[ns], title)
            summary["haptic"] = h
            if fig:
                manifest["figures"].append(fig)
        summary.update(bag=os.path.abspath(done[ns]), figures=[f["file"] for f in manifest["figures"]],
                       csv=manifest["csv"], wall_time_s=run_wall)
        entries.append(manifest)
        report_json = os.path.join(out_dir, name[ns] + "_report.json")
        with open(report_json, "w") as f:
            json.dump(summary, f, indent=1)
        print("  recorded %.1f s of sim time in %.1f s wall (%.1fx real time)" %
              (summary["sim_time"], run_wall, summary["sim_time"] / max(run_wall, 1e-3)))
        print("  bag: %s" % summary["bag"])
        print("  csv: %s" % summary["csv"])
        print("  report: %s" % report_json)
        for f in summary["figures"]:
            print("  plot: %s" % f)
    if entries:
        plots.write_manifest(entries, os.path.join(out_dir, "%s_manifest.json" % title.replace(" ", "_")))
    sys.stdout.flush()
    # The bag is closed: the loaders need no clean unload (the launch ends the manager anyway).
    for p in loaders:
        if p.poll() is None:
            p.send_signal(signal.SIGINT)
    for p in loaders:
        try:
            p.wait(timeout=1.0)
        except subprocess.TimeoutExpired:
            p.kill()
    del subs
    rospy.signal_shutdown("scenario finished")
    sys.exit(0 if ok else 1)


def end_launch():
    """~end_launch (true for a scenario run by hand, false under rostest): when the report is done,
    or failed, it ends the roslaunch that started it with SIGINT, as Ctrl-C would: a quiet shutdown,
    where a required node that exits makes roslaunch print a red "REQUIRED process [report] has
    died!" after every successful run."""
    if not END_LAUNCH[0]:
        return
    sys.stdout.flush()
    try:  # never a rostest (a test reads the report's files after it): only a roslaunch
        parent = open("/proc/%d/cmdline" % os.getppid(), "rb").read().split(b"\0")
    except OSError:
        parent = []
    if any(os.path.basename(a) == b"rostest" for a in parent[:2]):
        return
    os.kill(os.getppid(), signal.SIGINT)


if __name__ == "__main__":
    try:
        main()
    finally:
        end_launch()
