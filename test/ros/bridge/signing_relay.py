#!/usr/bin/env python3
"""A MAVLink 2 signing relay between mavlink_bridge and the (unsigned) board emulator, for the
signed closed loop (bridge_wire_signing_test.py test_3): the board side of the signing is
pymavlink's, the board behind it the simulator.

  bridge -> relay: each frame's signature checked with pymavlink (counted), forwarded unchanged
                   (the emulator's MAVLink C parser, without a key, accepts signed frames);
  emulator -> relay: each frame decoded and packed again signed with the key (pymavlink), sent to
                     the bridge, whose ~signing/require_incoming checks it.
Counts on `signing_relay/status` (std_msgs/String, "key=value ...").
Usage (mavlink_python): signing_relay.py KEY_FILE BRIDGE_SIDE_PORT BRIDGE_PORT BOARD_SIDE_PORT BOARD_PORT
"""
import os
import select
import socket
import time
import sys

import rospy
from std_msgs.msg import String

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from fake_board import setup_signing  # noqa: E402
import aerial_phri_mavlink as mav  # noqa: E402


def main():
    args = rospy.myargv(sys.argv)[1:]
    key_file, bridge_side, bridge_port, board_side, board_port = args[0], *map(int, args[1:5])
    with open(key_file) as f:
        key = bytes.fromhex(f.read().strip())
    rospy.init_node('signing_relay')
    pub = rospy.Publisher('signing_relay/status', String, queue_size=1, latch=True)
    to_bridge = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    to_bridge.bind(('127.0.0.1', bridge_side))
    to_board = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    to_board.bind(('127.0.0.1', board_side))
    checker = mav.MAVLink(None)  # checks the bridge's signatures
    setup_signing(checker, key, sign_outgoing=False)
    reader = mav.MAVLink(None)  # reads the emulator's unsigned frames
    signer = mav.MAVLink(None)
    setup_signing(signer, key)
    counts = {'bridge_good': 0, 'bridge_bad': 0, 'board_signed': 0, 'board_unreadable': 0}
    next_status = 0.0
    while not rospy.is_shutdown():
        ready, _, _ = select.select([to_bridge, to_board], [], [], 0.05)
        for s in ready:
            data = s.recv(4096)
            if s is to_bridge:
                try:
                    n = len(checker.parse_buffer(data) or [])
                    counts['bridge_good'] += n
                except mav.MAVError:
                    counts['bridge_bad'] += 1
                to_board.sendto(data, ('127.0.0.1', board_port))
            else:
                try:
                    msgs = reader.parse_buffer(data) or []
                except mav.MAVError:
                    counts['board_unreadable'] += 1
                    continue
                for m in msgs:
                    signer.srcSystem, signer.srcComponent = m.get_srcSystem(), m.get_srcComponent()
                    to_bridge.sendto(m.pack(signer), ('127.0.0.1', bridge_port))
                    counts['board_signed'] += 1
        now = time.monotonic()
        if now >= next_status:
            pub.publish(String(' '.join('%s=%d' % kv for kv in sorted(counts.items()))))
            next_status = now + 0.5
    pub.publish(String(' '.join('%s=%d' % kv for kv in sorted(counts.items()))))


if __name__ == '__main__':
    main()
