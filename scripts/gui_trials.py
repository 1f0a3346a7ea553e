#!/usr/bin/python3
"""Bad-input trials of the workstation (issue 20): the GUI opens the same damaged, crafted and
absurd sessions, scenes, BVH files and skeleton maps as the CLI trials, each run as a user would
script it (`reachlab --open-session F --screenshot out.png`, `--scene F`, `--bvh F`).

    /usr/bin/python3 scripts/gui_trials.py build/release/app/reachlab build/release/app/reachlab-cli \
        [--work DIR] [--only sessions|scenes|bvh|maps]

Starts its own Xvfb (Debian `xvfb`). The corpora are fault_trials.py's. Classes:

clean        the window ended by itself: exit 3 and a message naming the file for a file it must
             refuse (and, for a scene or a BVH, the screenshot of the window with its error banner
             was still written); exit 0 for a damaged session the CLI's `info` also still reads, or
             a mutated text file that is still valid
crash        killed by a signal (SIGSEGV, SIGABRT: an uncaught exception, ...)
hang         no end within the time limit, or ran into the memory limit
silent-wrong exit 0 on a file the CLI refuses (or on one that must be refused)
wrong exit   ended, but not with exit 3 and a message
"""
import argparse
import os
import shutil
import subprocess
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import fault_trials as ft  # noqa: E402  (the corpora and the run/table helpers)

GUI_TIMEOUT_S = 45
ft.MEMORY_LIMIT = 8 << 30  # llvmpipe's OpenGL maps more address space than a CLI command


def start_display():
    for number in range(77, 120):
        if os.path.exists(f"/tmp/.X{number}-lock"):
            continue
        server = subprocess.Popen(["Xvfb", f":{number}", "-screen", "0", "1600x1000x24", "-nolisten", "tcp"],
                                  stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        time.sleep(1.0)
        if server.poll() is None:
            os.environ["DISPLAY"] = f":{number}"
            return server
    sys.exit("cannot start Xvfb")


def gui_run(gui, args, screenshot):
    if os.path.exists(screenshot):
        os.remove(screenshot)
    return ft.run([gui, "--no-settings", *args, "--screenshot", screenshot], timeout=GUI_TIMEOUT_S)


def classify_refused(r, screenshot=None, mutated=False):
    """A run on a file the window must refuse (or, if mutated, may still accept)."""
    outcome = ft.classify_bad(r)
    if outcome == "silent-wrong" and mutated:
        return "clean"
    if outcome == "clean" and screenshot is not None and not os.path.exists(screenshot):
        return "wrong exit"  # the window must still show what went wrong
    return outcome


def session_trials(gui, cli, work, table, truncation_count, flip_count):
    base = ft.make_base_session(cli, work)
    shot = os.path.join(work, "session.png")
    r = gui_run(gui, ["--open-session", base, "--seek", "10"], shot)
    if r.code != 0:
        sys.exit(f"the window cannot open the intact session: {ft.describe(r)}")

    def compare_with_cli(kind, what, path):
        # A damaged copy is clean when the window does what the CLI's reader does with it.
        cli_accepts = ft.run([cli, "--json", "info", path]).code == 0
        r = gui_run(gui, ["--open-session", path, "--seek", "10"], shot)
        outcome = ft.classify_bad(r)
        if outcome == "silent-wrong" and (cli_accepts or "reachlab: warning:" in r.err):
            # Opened: right when the CLI's reader reads it too, or when the window says what is
            # damaged (as `report` warns and skips an analysis it cannot read).
            outcome = "clean"
        table.add(kind, outcome, f"{what} -> {ft.describe(r)} (cli info {'accepts' if cli_accepts else 'refuses'})")

    for what, path in ft.truncations(base, work, truncation_count):
        compare_with_cli("GUI: session truncations", what, path)
        os.remove(path)
    for what, path in ft.byte_flips(base, work, flip_count):
        compare_with_cli("GUI: session byte flips", what, path)
        os.remove(path)
    for name, path in ft.crafted_sessions(base, work).items():
        compare_with_cli("GUI: crafted HDF5 sessions", name, path)
    for name, path in ft.special_files(work).items():
        r = gui_run(gui, ["--open-session", path], shot)
        table.add("GUI: session path not a file", ft.classify_bad(r), f"{name} -> {ft.describe(r)}")


def scene_trials(gui, work, table):
    special = ft.special_files(work)
    scenes = ft.write_corpus(work, "scenes", ft.scene_corpus(work), ".json")
    scenes.update({"path is " + k: v for k, v in special.items()})
    shot = os.path.join(work, "scene.png")
    for name, path in scenes.items():
        target = os.path.join(work, os.path.basename(path)) if os.path.dirname(path).endswith("scenes") else path
        if target != path:
            shutil.copyfile(path, target)
        r = gui_run(gui, ["--demo", "imaginary-box", "--frames", "5", "--scene", target], shot)
        table.add("GUI: scene JSON (--scene)", classify_refused(r, shot, ft.mutated(name)), f"{name}: {ft.describe(r)}")


def bvh_trials(gui, work, table):
    special = ft.special_files(work)
    bvh = ft.write_corpus(work, "bvh", ft.bvh_corpus(work), ".bvh")
    bvh.update({"path is " + k: v for k, v in special.items()})
    shot = os.path.join(work, "bvh.png")
    for name, path in bvh.items():
        r = gui_run(gui, ["--bvh", path, "--frames", "5"], shot)
        table.add("GUI: BVH (--bvh)", classify_refused(r, shot, ft.mutated(name)), f"{name}: {ft.describe(r)}")


def map_trials(gui, work, table):
    maps = {"every point to Hips": "\n".join(f"{p} Hips" for p in (
        "pelvis hip_left hip_right knee_left knee_right ankle_left ankle_right neck head shoulder_left "
        "shoulder_right elbow_left elbow_right wrist_left wrist_right").split()) + "\n",
            "unknown key": "elbow_middle Hips\n", "units -1": "units -1\n", "up equals forward": "up +y\nforward +y\n"}
    paths = ft.write_corpus(work, "maps", maps, ".txt")
    paths.update({"path is " + k: v for k, v in ft.special_files(work).items() if k != "missing"})
    clip = os.path.join(ft.SHARED, "data", "bvh", "cmu_115_02.bvh")
    shot = os.path.join(work, "map.png")
    for name, path in paths.items():
        r = gui_run(gui, ["--bvh", clip, "--skeleton-map", path, "--frames", "5"], shot)
        table.add("GUI: skeleton maps (--skeleton-map)", classify_refused(r, shot), f"{name}: {ft.describe(r)}")


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("gui")
    parser.add_argument("cli")
    parser.add_argument("--work", default="/tmp/reachlab_gui_trials")
    parser.add_argument("--shared", default=os.path.join(os.path.dirname(__file__), "..", "..", "shared"))
    parser.add_argument("--only", choices=["sessions", "scenes", "bvh", "maps"], action="append")
    parser.add_argument("--truncations", type=int, default=15)
    parser.add_argument("--flips", type=int, default=15)
    a = parser.parse_args()
    ft.SHARED = os.path.abspath(a.shared)
    gui, cli = os.path.abspath(a.gui), os.path.abspath(a.cli)
    os.makedirs(a.work, exist_ok=True)
    only = set(a.only or ["sessions", "scenes", "bvh", "maps"])
    server = start_display()
    table = ft.Table()
    try:
        if "sessions" in only:
            session_trials(gui, cli, a.work, table, a.truncations, a.flips)
        if "scenes" in only:
            scene_trials(gui, a.work, table)
        if "bvh" in only:
            bvh_trials(gui, a.work, table)
        if "maps" in only:
            map_trials(gui, a.work, table)
    finally:
        server.terminate()
    table.print()
    bad = sum(row[c] for row in table.rows.values() for c in ("crash", "hang", "silent-wrong", "wrong exit"))
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
