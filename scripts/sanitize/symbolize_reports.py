#!/usr/bin/env python3
"""Symbolise the `<null>` frames of sanitizer reports offline (a reading aid, never a verdict).

  symbolize_reports.py --lib-dir DIR [--lib-dir DIR ...] FILE...

writes FILE.symbolised next to each FILE (a TSan/ASan report file, or any log holding reports),
identical but for the frames whose function is `<null>`: each becomes what llvm-symbolizer finds
at its MODULE+0xOFF, inline frames expanded innermost first as #N, #N.1, #N.2, each keeping the
module+offset. MODULE is looked up in each --lib-dir and its aerial_phri/ subdirectory, then in
the Debian library directories (their -dbgsym packages, if installed, are found by build id).

Why: GCC 12's libsanitizer symbolises in-process with libbacktrace, which learns the loaded
modules once; the nodelet libraries class_loader dlopen's later stay unknown to it and come out
as `#2 <null> <null> (libaerial_phri_sim_nodelets.so+0x9aab0)`. llvm-symbolizer, not addr2line:
addr2line names the wrong *file* for inlined frames on these DWARF 5 objects. The printed offset
is already pc-1 (inside the call instruction), so it is used as printed. Whatever cannot be
resolved is left as it was; exit status 0 always (2 for bad arguments): never fails a test run.
"""
import argparse
import os
import re
import shutil
import subprocess
import sys

SYSTEM_DIRS = ['/usr/lib/x86_64-linux-gnu', '/lib/x86_64-linux-gnu']
SYMBOLIZER = shutil.which('llvm-symbolizer') or '/usr/bin/llvm-symbolizer'
# TSan's frame format ("    #%n %f %S %M"): function <null>, location <null> or a file.
TSAN_FRAME = re.compile(r'^([^#]*\s)#(\d+) <null> (\S+) \(([^\s()]+)\+0x([0-9a-f]+)\)\s*$')
# ASan's ("    #%n %p %F %L"): no function means nothing between the PC and "(module+off)".
ASAN_FRAME = re.compile(r'^([^#]*\s)#(\d+) (0x[0-9a-f]+) +\(([^\s()]+)\+0x([0-9a-f]+)\)'
                        r'(?: \(BuildId: [0-9a-f]+\))?\s*$')


def match_frame(line):
    """(regex match, is_asan) for an unsymbolised frame line, else (None, False)."""
    m = TSAN_FRAME.match(line)
    if m:
        return m, False
    return ASAN_FRAME.match(line), True


def find_module(mod, lib_dirs):
    name = os.path.basename(mod)  # ASan prints full paths, TSan basenames
    dirs = [d2 for d in lib_dirs for d2 in (d, os.path.join(d, 'aerial_phri'))] + SYSTEM_DIRS
    for d in dirs:
        p = os.path.join(d, name)
        if os.path.isfile(p):  # isfile: devel/lib/nodelet is a directory, not the executable
            return p
    return mod if os.path.isabs(mod) and os.path.isfile(mod) else None


def location(loc):
    """llvm-symbolizer's file:line:col as the sanitizers print it (no :0 parts, <null> if unknown)."""
    if loc.startswith('??'):
        return '<null>'
    parts = loc.rsplit(':', 2)
    if len(parts) != 3 or not (parts[1].isdigit() and parts[2].isdigit()):
        return loc
    path = os.path.normpath(parts[0]) if parts[0].startswith('/') else parts[0]  # drop ../
    return path + ''.join(':' + n for n in parts[1:] if n != '0')


def symbolise(path, offsets):
    """{offset: [(func, loc)] innermost first} for what llvm-symbolizer resolves in one module."""
    offsets = sorted(offsets)
    try:  # one process per module, every offset in one batch: the debug info is read once
        out = subprocess.run([SYMBOLIZER, '--obj=' + path, '-i', '-f', '-C'],
                             input=''.join('0x%x\n' % o for o in offsets), capture_output=True,
                             text=True, errors='replace', timeout=600).stdout
    except (OSError, subprocess.SubprocessError):
        return {}
    blocks = out.rstrip('\n').split('\n\n')  # one block of func/loc line pairs per offset
    if len(blocks) != len(offsets):  # out of step: trust none of it
        return {}
    result = {}
    for off, block in zip(offsets, blocks):
        lines = block.split('\n')
        frames = [(lines[i], location(lines[i + 1])) for i in range(0, len(lines) - 1, 2)]
        if frames and any(f != '??' for f, _ in frames):
            result[off] = [(f if f != '??' else '<null>', l) for f, l in frames]
    return result


def rewrite(line, m, asan, frames):
    prefix, n, mod, off = m.group(1), m.group(2), m.group(4), m.group(5)
    out = []
    for k, (func, loc) in enumerate(frames):
        num = n if k == 0 else '%s.%d' % (n, k)
        where = '' if asan and loc == '<null>' else ' ' + loc
        pc = m.group(3) + ' in ' if asan else ''
        out.append('%s#%s %s%s%s (%s+0x%s)' % (prefix, num, pc, func, where, mod, off))
    eol = line[len(line.rstrip('\r\n')):]  # the line's own ending, kept
    return (eol or '\n').join(out) + eol


def main():
    ap = argparse.ArgumentParser(description='Symbolise the <null> frames of sanitizer reports '
                                 'into FILE.symbolised (llvm-symbolizer, offline).')
    ap.add_argument('--lib-dir', action='append', required=True, metavar='DIR',
                    help='where our libraries are (devel/lib; its aerial_phri/ is searched too)')
    ap.add_argument('files', nargs='+', metavar='FILE')
    args = ap.parse_intermixed_args()
    for d in args.lib_dir:
        if not os.path.isdir(d):
            ap.error('--lib-dir %s: not a directory' % d)

    # Pass 1: every (module, offset) of every file, so each module is read once for all files.
    wanted, readable = {}, []
    for f in args.files:
        try:
            with open(f, errors='surrogateescape') as fh:
                for line in fh:
                    m, _ = match_frame(line)
                    if m:
                        wanted.setdefault(m.group(4), set()).add(int(m.group(5), 16))
            readable.append(f)
        except OSError as e:
            print('[aerial_phri] %s: not read (%s)' % (f, e.strerror))
    resolved = {}  # (module, offset) -> frames
    for mod, offs in sorted(wanted.items()):
        path = find_module(mod, args.lib_dir)
        if path:
            resolved.update(((mod, o), fr) for o, fr in symbolise(path, offs).items())

    # Pass 2: copy each file, rewriting the frames that were resolved.
    for f in readable:
        done = left = 0
        out_path = f + '.symbolised'
        try:
            # newline='' and surrogateescape: every other byte is copied exactly as it was
            with open(f, newline='', errors='surrogateescape') as fh, \
                    open(out_path, 'w', newline='', errors='surrogateescape') as out:
                for line in fh:
                    m, asan = match_frame(line)
                    frames = m and resolved.get((m.group(4), int(m.group(5), 16)))
                    if frames:
                        out.write(rewrite(line, m, asan, frames))
                        done += 1
                    else:
                        out.write(line)
                        left += bool(m)
        except OSError as e:
            print('[aerial_phri] %s: not written (%s)' % (out_path, e.strerror))
            continue
        print('[aerial_phri] %s: %d frames symbolised, %d left as <null> -> %s'
              % (f, done, left, os.path.basename(out_path)))
    return 0


if __name__ == '__main__':
    sys.exit(main())
