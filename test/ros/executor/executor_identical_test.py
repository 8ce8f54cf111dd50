#!/usr/bin/python3
"""Inline and threads executors give the same run (issue 11: "odometry bit-identical between
executor:=inline and executor:=threads for the push-interaction scenario with observer and
admittance").

The test flies executor_flight.launch twice against this rostest's master, once per executor,
with the same push (2 N along +x from t = 15 s for 3 s, latched here before either simulator
starts, so it acts at its stamp in both runs), and compares the lockstep recorder's bags:
every odometry t_0 ... t_N must be there once and byte for byte the same in both runs, and so
must every answer of the loop (rotor commands, nominal and shaped references, wrench estimates).
It also checks that each run really used the executor it asked for (the simulator's stats file),
that no lockstep timeout fired, and that the scenario does something (the admittance yields to
the push: the vehicle moves along +x by several cm, F/K = 2 N / 30 N/m = 6.7 cm)."""
import os
import signal
import subprocess
import sys
import tempfile
import time
import unittest

import rosbag
import rospy
import rostest
import yaml
from aerial_phri.msg import Push
from std_msgs.msg import String

PKG = "aerial_phri"
NS = "/hex"
LOOP_TOPICS = ["motor_speed/command", "reference/nominal", "reference", "wrench/estimate", "wrench/estimate/untared",
               "wrench/true"]
# The participants' answers the simulator awaits (controller, trajectory, admittance, observer): one
# for every state t_0 .. t_N in each run, whichever executor ran them.
ANSWER_TOPICS = ["motor_speed/command", "reference/nominal", "reference", "wrench/estimate"]


def fly(executor, tmp, stop_after):
    """One run; returns (bag path, stats dict, wall seconds) or raises AssertionError."""
    bag = os.path.join(tmp, "executor_%s.bag" % executor)
    stats = os.path.join(tmp, "stats_%s.yaml" % executor)
    log = open(os.path.join(tmp, "launch_%s.log" % executor), "w")
    done = []
    sub = rospy.Subscriber(NS + "/recorder/done", String, lambda m: done.append(m.data))
    wall0 = time.time()
    launch = subprocess.Popen(["roslaunch", PKG, "executor_flight.launch", "executor:=" + executor,
                               "bag:=" + bag, "stats_file:=" + stats, "stop_after:=%g" % stop_after],
                              stdout=log, stderr=subprocess.STDOUT, preexec_fn=os.setsid)
    try:
        while (bag not in done or not os.path.exists(stats)) and time.time() - wall0 < 75.0 * float(os.environ.get("AERIAL_PHRI_TEST_TIME_SCALE", "1")) and \
                launch.poll() is None and not rospy.is_shutdown():
            time.sleep(0.05)
        wall = time.time() - wall0
    finally:
        if launch.poll() is None:
            os.killpg(os.getpgid(launch.pid), signal.SIGINT)
            try:
                launch.wait(timeout=20)
            except subprocess.TimeoutExpired:
                os.killpg(os.getpgid(launch.pid), signal.SIGKILL)
                launch.wait()
        sub.unregister()
        log.close()
    if bag not in done or not os.path.exists(stats):
        with open(log.name) as f:
            tail = f.read()[-3000:]
        raise AssertionError("executor %s: no complete run (recorder/done %s, stats %s); launch log:\n%s"
                             % (executor, done, os.path.exists(stats), tail))
    with open(stats) as f:
        return bag, yaml.safe_load(f), wall


def read_bag(path):
    """{topic: [(stamp ns, serialized bytes)]} in recording order."""
    out = {}
    with rosbag.Bag(path) as b:
        for topic, raw, _ in b.read_messages(raw=True):
            out.setdefault(topic, []).append(raw[1])
    return out


def stamps_of(path, topic):
    """Header stamps (ns) of a topic's messages in recording order."""
    with rosbag.Bag(path) as b:
        return [m.header.stamp.to_nsec() for _, m, _ in b.read_messages(topics=[topic])]


def stamps_and_x(path, topic):
    st, xs = [], []
    with rosbag.Bag(path) as b:
        for _, m, _ in b.read_messages(topics=[topic]):
            st.append(m.header.stamp.to_nsec())
            xs.append(m.pose.pose.position.x)
    return st, xs


class ExecutorIdentical(unittest.TestCase):
    def test_inline_equals_threads(self):
        stop_after = float(rospy.get_param("~stop_after"))
        period = float(rospy.get_param("~period"))
        push_pub = rospy.Publisher(NS + "/push", Push, queue_size=1, latch=True)
        p = Push()
        p.header.stamp = rospy.Time.from_sec(15.0)
        p.header.frame_id = "world"
        p.force.x = 2.0
        p.duration = 3.0
        push_pub.publish(p)
        with tempfile.TemporaryDirectory() as tmp:
            runs = {}
            for executor in ("inline", "threads"):
                runs[executor] = fly(executor, tmp, stop_after)
                bag, st, wall = runs[executor]
                print("[executor_identical] %s: %.0f s sim in %.1f s wall incl. start-up; loop %.1fx real time, "
                      "median answer latency %.1f us, %s participants inline, %s stalls, %d timeouts"
                      % (executor, stop_after, wall, st["realtime_factor"], st["answer_latency_median_us"],
                         st.get("inline_participants"), st.get("inline_stalls"), st["lockstep_timeouts"]),
                      flush=True)
                self.assertEqual(st["executor"], executor, "the simulator did not use executor %s" % executor)
                if st["lockstep_timeouts"] != 0:  # name who did not answer (the simulator's warnings)
                    with open(os.path.join(tmp, "launch_%s.log" % executor)) as f:
                        said = [line for line in f if "lockstep timeout" in line or "did not answer" in line]
                    self.fail("%s: %d lockstep timeouts fired:\n%s" % (executor, st["lockstep_timeouts"], "".join(said[-20:])))
                self.assertEqual(st["dropped_participants"], [], executor + ": a participant was dropped")
            # Inline really ran the manager's participants: controller, trajectory, observer,
            # admittance, recorder.
            self.assertEqual(runs["inline"][1]["inline_participants"], 5)

            a = read_bag(runs["inline"][0])
            b = read_bag(runs["threads"][0])
            # Every state t_0 .. t_N once, in order (the recorder writes each stamp once).
            n = int(round(stop_after / period))
            expected = [k * int(round(period * 1e9)) for k in range(n + 1)]
            st_a, x_a = stamps_and_x(runs["inline"][0], NS + "/odometry")
            st_b, _ = stamps_and_x(runs["threads"][0], NS + "/odometry")
            self.assertEqual(st_a, expected, "inline: odometry stamps missing or repeated")
            self.assertEqual(st_b, expected, "threads: odometry stamps missing or repeated")
            # The scenario does something: the admittance yields to the 2 N push (F/K 6.7 cm).
            i0, i1 = expected.index(int(14.9e9)), expected.index(int(18.0e9))
            x_rest = x_a[i0]
            dx = max(x_a[i0:i1]) - x_rest
            print("[executor_identical] push 2 N along +x for 3 s: peak displacement %.4f m (F/K = 0.067 m)" % dx)
            self.assertGreater(dx, 0.03, "the vehicle did not yield to the push: the scenario is not exercised")
            # Requirement: bit-identical odometry, every stamp; the loop's answers too.
            oa, ob = a[NS + "/odometry"], b[NS + "/odometry"]
            first = next((k for k, (u, v) in enumerate(zip(oa, ob)) if u != v), None)
            self.assertIsNone(first, "odometry differs first at t = %.3f s" % (first * period if first is not None else 0))
            self.assertEqual(len(oa), len(ob))
            # The answers to the last state t_N race the recorder closing its bag at stop_after (it
            # closes once it has written t_N; in the threads executor the controller's answer to t_N
            # may come a moment later, and it answers no further state): compare every answer to
            # t_0 .. t_{N-1}, and t_N's where both bags have it.
            last = expected[-1]
            # Each run on its own first: an answer missing or recorded twice in both runs would
            # still compare equal (issue 20: the recorder once missed the first answer under load).
            for executor in ("inline", "threads"):
                for t in LOOP_TOPICS:
                    st = stamps_of(runs[executor][0], NS + "/" + t)
                    twice = sorted(x for x in set(st) if st.count(x) > 1)
                    self.assertEqual(twice, [], "%s: %s recorded twice at stamps (ns) %s" % (executor, t, twice[:10]))
                    if t in ANSWER_TOPICS:
                        got = [x for x in st if x != last]
                        missing = sorted(set(expected[:-1]) - set(got))
                        self.assertEqual(got, expected[:-1], "%s: %s answers not t_0 .. t_N-1 once each, in order "
                                         "(missing stamps (ns): %s)" % (executor, t, missing[:10]))
            for t in LOOP_TOPICS:
                ta, tb = a.get(NS + "/" + t, []), b.get(NS + "/" + t, [])
                sa, sb = stamps_of(runs["inline"][0], NS + "/" + t), stamps_of(runs["threads"][0], NS + "/" + t)
                if (sa.count(last) > 0) != (sb.count(last) > 0):
                    ta = [m for m, st in zip(ta, sa) if st != last]
                    tb = [m for m, st in zip(tb, sb) if st != last]
                    print("[executor_identical] %s: the answer to the last state t_N = %.3f s is in one bag only "
                          "(the bag closed first): compared up to t_N-1" % (t, last * 1e-9), flush=True)
                self.assertGreater(len(ta), n // 2, t + ": not recorded")
                why = ""
                if len(ta) != len(tb):  # name the stamps, not only the counts
                    sa, sb = stamps_of(runs["inline"][0], NS + "/" + t), stamps_of(runs["threads"][0], NS + "/" + t)
                    why = ("inline %d, threads %d; stamps (ns) only inline: %s; only threads: %s; repeated inline: "
                           "%s; repeated threads: %s"
                           % (len(ta), len(tb), sorted(set(sa) - set(sb))[:10], sorted(set(sb) - set(sa))[:10],
                              sorted(x for x in set(sa) if sa.count(x) > 1)[:10],
                              sorted(x for x in set(sb) if sb.count(x) > 1)[:10]))
                self.assertEqual(len(ta), len(tb), t + ": a different number of messages: " + why)
                first = next((k for k, (u, v) in enumerate(zip(ta, tb)) if u != v), None)
                self.assertIsNone(first, "%s differs first at message %s" % (t, first))
            print("[executor_identical] odometry: %d states bit-identical (requirement: every stamp); %s "
                  "identical too" % (len(oa), ", ".join("%s %d" % (t, len(a[NS + "/" + t])) for t in LOOP_TOPICS)))


if __name__ == "__main__":
    rospy.init_node("executor_identical_test")
    rostest.rosrun(PKG, "executor_identical", ExecutorIdentical, sys.argv)
