#!/usr/bin/env python3
"""Checks every project include against the room table of docs/architecture.md.

A file in room R may include files of R and of the rooms the table lists for R; a test in
tests/X/ may include what room X may, X itself, its own folder's helpers and tests/support, unless
the table has a row of its own for tests/X. Every included path must exist
(from the repository root), and every C++ file must belong to a room of the table. The rooms of the
installed library (estimators, plants) are included through their installed prefix, as
"stobench/estimators/...", everywhere, so the same line compiles in this tree and against an
installed one; every other room is included from the repository root.
Usage: include_direction_test.py [REPOSITORY_ROOT]   (exit 1 and one line per violation on failure)
"""

import pathlib
import re
import subprocess
import sys

ROW = re.compile(r"^\|\s*`([^`]+)`\s*\|(.*)\|\s*$")
INCLUDE = re.compile(r'^\s*#\s*include\s+"([^"]+)"', re.MULTILINE)
SOURCE_SUFFIXES = {".h", ".cc", ".in"}
INSTALLED_PREFIX = "stobench/"
INSTALLED_ROOMS = {"estimators", "plants"}


def room_table(architecture_md):
    """{room: set of rooms it may include}, from the table under 'Which room may include which'."""
    text = architecture_md.read_text(encoding="utf-8")
    section = text.split("## Which room may include which", 1)
    if len(section) != 2:
        raise SystemExit(f"{architecture_md}: no section '## Which room may include which'")
    table = {}
    for line in section[1].split("\n## ", 1)[0].splitlines():
        match = ROW.match(line)
        if match:
            table[match.group(1)] = set(re.findall(r"`([^`]+)`", match.group(2)))
    if not table:
        raise SystemExit(f"{architecture_md}: the room table is empty")
    for room, allowed in table.items():
        unknown = allowed - table.keys()
        if unknown:
            raise SystemExit(f"{architecture_md}: room {room} may include unknown rooms {sorted(unknown)}")
    return table


def room_of(path, rooms):
    """The room of the longest folder prefix of path, or None."""
    best = None
    for room in rooms:
        if path == room or path.startswith(room + "/"):
            if best is None or len(room) > len(best):
                best = room
    return best


def allowed_rooms(path, table):
    """(the file's room, the rooms it may include) or (None, None) for a file in no room."""
    own = room_of(path, [room for room in table if room.startswith("tests/")])
    if own is not None:
        return own, table[own] | {own}
    if path.startswith("tests/"):
        mirrored = room_of(path[len("tests/"):], table)
        if mirrored is None:
            return None, None
        return "tests/" + mirrored, table[mirrored] | {mirrored, "tests/" + mirrored, "tests/support"}
    room = room_of(path, table)
    if room is None:
        return None, None
    return room, table[room] | {room}


def violations(root, table):
    files = subprocess.run(["git", "-C", str(root), "ls-files", "--cached", "--others", "--exclude-standard"],
                           check=True, capture_output=True, text=True).stdout.split()
    found = []
    for name in sorted(files):
        path = root / name
        if path.suffix not in SOURCE_SUFFIXES or not path.is_file() or "corpus" in path.parts:
            continue
        room, allowed = allowed_rooms(name, table)
        if room is None:
            found.append(f"{name}: in no room of docs/architecture.md (add its folder to the table)")
            continue
        text = path.read_text(encoding="utf-8", errors="replace")
        for match in INCLUDE.finditer(text):
            written = match.group(1)
            line = text.count("\n", 0, match.start()) + 1
            included = written.removeprefix(INSTALLED_PREFIX)
            installed_room = included.split("/", 1)[0] in INSTALLED_ROOMS
            if installed_room != written.startswith(INSTALLED_PREFIX):
                spelling = INSTALLED_PREFIX + included if installed_room else included
                found.append(f"{name}:{line}: includes \"{written}\"; write it as \"{spelling}\" "
                             f"(only {', '.join(sorted(INSTALLED_ROOMS))} are included through {INSTALLED_PREFIX})")
                continue
            if not (root / included).is_file():
                found.append(f"{name}:{line}: includes \"{included}\", which is not a file of the repository "
                             "(includes are written from the repository root)")
                continue
            target = allowed_rooms(included, table)[0] if included.startswith("tests/") else room_of(included, table)
            if target is None:
                found.append(f"{name}:{line}: includes \"{included}\", which is in no room")
            elif target not in allowed:
                found.append(f"{name}:{line}: room {room} includes \"{included}\" of room {target}; "
                             f"{room} may include only {', '.join(sorted(allowed))} (docs/architecture.md)")
    return found


def main():
    root = pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else pathlib.Path(__file__).resolve().parents[2])
    table = room_table(root / "docs" / "architecture.md")
    found = violations(root, table)
    for line in found:
        print(line)
    print(f"include direction: {len(table)} rooms, {len(found)} violations")
    return 1 if found else 0


if __name__ == "__main__":
    sys.exit(main())
