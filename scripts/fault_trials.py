#!/usr/bin/python3
"""Fault and bad-input trials of reachlab-cli (issue 20): every reader gets a corpus of damaged,
crafted and absurd files, the recorder is killed and runs out of disk, and each run is classed.

    /usr/bin/python3 scripts/fault_trials.py build/release/app/reachlab-cli [--work DIR] [--only KIND]

Needs python3-h5py and python3-numpy (resources/debian-packages.txt); the disk-full trials need
root (they mount a small tmpfs) and are skipped otherwise. Prints the trial table:

    kind | count | clean | crash | hang | silent-wrong | wrong exit

clean        the command ended by itself with exit 3 and a message (bad input), or exit 0 on an
             input that is still valid (a recovered crash file with a warning; a byte flip in
             unused space, whose output equals the intact file's)
crash        killed by a signal (SIGSEGV, SIGABRT, ...)
hang         no end within the time limit, or more than the memory limit
silent-wrong exit 0 with output that differs from the intact file's and no warning, or a bad
             file accepted
wrong exit   ended cleanly but with another exit code than the contract's 3 for a bad input file
"""
import argparse
import json
import os
import random
import resource
import shutil
import signal
import stat
import subprocess
import sys
import time
import zlib

TIMEOUT_S = 30
MEMORY_LIMIT = 4 << 30  # address space of a command: more means "does not end sanely"


class Run:
    def __init__(self, code, signal_number, seconds, out, err, timed_out):
        self.code, self.signal, self.seconds = code, signal_number, seconds
        self.out, self.err, self.timed_out = out, err, timed_out


def run(cmd, timeout=TIMEOUT_S, cwd=None):
    def limit():
        resource.setrlimit(resource.RLIMIT_AS, (MEMORY_LIMIT, MEMORY_LIMIT))
        os.setsid()

    t0 = time.time()
    p = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, preexec_fn=limit, cwd=cwd)
    try:
        out, err = p.communicate(timeout=timeout)
        timed_out = False
    except subprocess.TimeoutExpired:
        os.killpg(p.pid, signal.SIGKILL)
        out, err = p.communicate()
        timed_out = True
    code = p.returncode
    return Run(code if code >= 0 else None, -code if code < 0 else None, time.time() - t0,
               out.decode(errors="replace"), err.decode(errors="replace"), timed_out)


class Table:
    COLUMNS = ["clean", "crash", "hang", "silent-wrong", "wrong exit"]

    def __init__(self):
        self.rows = {}
        self.details = []

    def add(self, kind, outcome, what):
        row = self.rows.setdefault(kind, {c: 0 for c in self.COLUMNS})
        row[outcome] += 1
        if outcome != "clean":
            self.details.append(f"{kind}: {outcome}: {what}")

    def print(self):
        print("| trial kind | count | " + " | ".join(self.COLUMNS) + " |")
        print("|---|---|" + "---|" * len(self.COLUMNS))
        for kind, row in self.rows.items():
            print(f"| {kind} | {sum(row.values())} | " + " | ".join(str(row[c]) for c in self.COLUMNS) + " |")
        for d in self.details:
            print("  " + d)


def mutated(name):
    """Random truncations and character changes of a valid text file may leave a valid file
    (a digit changed, a trailing optional key cut): accepting those is right."""
    return name.startswith(("truncated at", "chars changed", "char changed"))


def classify_text(r, name):
    outcome = classify_bad(r)
    return "clean" if outcome == "silent-wrong" and mutated(name) else outcome


def describe(r):
    return f"exit {r.code} signal {r.signal} {r.seconds:.1f} s: {r.err.strip()[-160:]}"


def classify_bad(r):
    """A run on an input that must be refused."""
    if r.timed_out:
        return "hang"
    if r.signal is not None or r.code in (134, 139):
        return "crash"
    if "std::bad_alloc" in r.err or "out of memory" in r.err or "Failed to allocate" in r.err:
        return "hang"  # ran into the memory limit
    if r.code == 0:
        return "silent-wrong"
    if r.code == 3 and r.err.strip():
        return "clean"
    return "wrong exit"


def normalise(text, paths):
    for p in paths:
        text = text.replace(p, "<session>")
    try:
        j = json.loads(text)
    except ValueError:
        return text
    for key in ("wall_s", "solve_seconds", "frames_per_second", "session", "created_utc"):
        j.pop(key, None)
    return json.dumps(j, sort_keys=True)


def classify_damaged(r, reference, paths):
    """A run on a damaged copy of a valid file: refusing it is clean, and so is reading it with a
    warning or with the same result as the intact file."""
    if r.timed_out:
        return "hang"
    if r.signal is not None or r.code in (134, 139):
        return "crash"
    if r.code == 0:
        if "warning" in r.err or '"warnings":["' in r.out:
            return "clean"
        return "clean" if normalise(r.out, paths) == reference else "silent-wrong"
    if r.code == 3 and r.err.strip():
        return "clean"
    return "wrong exit"


# ---------------------------------------------------------------- corpus: sessions


def session_commands(cli, path, work):
    # reanalyze writes into the file: it runs on a copy of a regular file, else on the path itself
    regular = os.path.isfile(path) and not stat.S_ISFIFO(os.stat(path).st_mode)
    copy = path + ".rw.h5" if regular else None
    return {
        "info": ([cli, "--json", "info", path], None),
        "report": ([cli, "--json", "report", path], None),
        "export": ([cli, "--json", "export", path, "--bvh", os.path.join(work, "export.bvh")], None),
        "reanalyze": ([cli, "--json", "reanalyze", copy or path, "--name", "trial"], copy),
    }


def run_session_command(cmd, copy_to, source):
    if copy_to:
        shutil.copyfile(source, copy_to)
    r = run(cmd)
    if copy_to and os.path.exists(copy_to):
        os.remove(copy_to)
    return r


def make_base_session(cli, work):
    base = os.path.join(work, "base.h5")
    meshes = os.path.join(work, "meshes")
    os.makedirs(meshes, exist_ok=True)
    with open(os.path.join(meshes, "product.obj"), "w") as f:  # a 30 cm box, metres
        f.write("v 0 0 0\nv 0.3 0 0\nv 0.3 0.3 0\nv 0 0.3 0\nv 0 0 0.3\nv 0.3 0 0.3\nv 0.3 0.3 0.3\nv 0 0.3 0.3\n"
                "f 1 2 3 4\nf 5 6 7 8\nf 1 2 6 5\nf 2 3 7 6\nf 3 4 8 7\nf 4 1 5 8\n")
    scene = os.path.join(work, "scene.json")
    with open(scene, "w") as f:
        json.dump({"reachlab_scene": 1, "name": "trial", "obstacles": [
            {"name": "product", "type": "mesh", "file": "meshes/product.obj", "position": [0.45, -0.2, 0.8]}],
            "targets": [{"name": "t", "position": [0.4, -0.25, 1.1]}]}, f)
    if os.path.exists(base):
        os.remove(base)
    r = run([cli, "synth", "--motion", "imaginary-box", "--seconds", "1", "--resolution", "160x120",
             "--images", "png", "--scene", scene, "--out", base], timeout=300)
    if r.code != 0:
        sys.exit("cannot record the base session: " + r.err)
    r = run([cli, "reanalyze", base, "--name", "a"], timeout=300)
    if r.code != 0:
        sys.exit("cannot reanalyse the base session: " + r.err)
    return base


# Crafted files a command may accept: it does not read the crafted part (image bytes, PIK
# settings), the file is valid after all (12 analyses in a compact group), or it warns and
# skips the damaged analysis (report, export) or writes a new one beside it (reanalyze).
STILL_USABLE = {
    "twelve_analyses": {"info", "report", "export", "reanalyze"},
    "png_claims_20000x20000": {"info", "report", "export", "reanalyze"},
    "pik_steps_2147483647": {"info", "report", "export"},
    "analysis_missing_dataset": {"report", "export", "reanalyze"},
}
VISION_ONLY = {"png_claims_20000x20000"}


def crafted_sessions(base, work):
    """Valid HDF5, crafted content: name -> path."""
    import h5py
    import numpy as np

    out = {}

    def variant(name, edit):
        path = os.path.join(work, f"crafted_{name}.h5")
        shutil.copyfile(base, path)
        with h5py.File(path, "r+") as f:
            edit(f)
        out[name] = path

    variant("hard_link_cycle", lambda f: f["frames/vision"].__setitem__("loop", f["frames"]))
    variant("soft_link_cycle", lambda f: f["frames/vision"].__setitem__("loop", h5py.SoftLink("/frames")))
    variant("external_link_self",
            lambda f: f["frames/vision"].__setitem__("loop", h5py.ExternalLink(os.path.basename(f.filename), "/")))

    def many_analyses(f):
        for i in range(12):
            f.copy("analyses/a", f"analyses/copy_{i}")
    variant("twelve_analyses", many_analyses)

    def huge_rows(f):
        for name in ("index", "t_s"):
            del f["frames"][name]
            f["frames"].create_dataset(name, shape=(100_000_000,), maxshape=(None,), chunks=(64,),
                                       dtype="i8" if name == "index" else "f8")
    variant("claims_1e8_rows", huge_rows)
    variant("image_size_100000",
            lambda f: f["calibration/image_size"].__setitem__(slice(None), [100000, 100000]))
    variant("image_width_attr_20000", lambda f: f["frames/images"].attrs.__setitem__("width", 20000))

    def big_png(f):
        # Frame 0's left image replaced by a PNG whose header claims 20000 x 20000 pixels.
        o, s = int(f["frames/images/left_offset"][0]), int(f["frames/images/left_size"][0])
        data = bytearray(f["frames/images/left_bytes"][o:o + s])
        data[16:24] = (20000).to_bytes(4, "big") + (20000).to_bytes(4, "big")
        data[29:33] = zlib.crc32(bytes(data[12:29])).to_bytes(4, "big")
        f["frames/images/left_bytes"][o:o + s] = np.frombuffer(bytes(data), dtype=np.uint8)
    variant("png_claims_20000x20000", big_png)

    def nan_time(f):
        t = f["frames/t_s"][:]
        t[5] = np.nan
        f["frames/t_s"][:] = t
    variant("nan_time", nan_time)

    def inf_goal(f):
        g = f["frames/goals/wrist_left_W"][:]
        g[3, 0] = np.inf
        f["frames/goals/wrist_left_W"][:] = g
    variant("inf_goal", inf_goal)

    def string_time(f):
        n = f["frames/t_s"].shape[0]
        del f["frames/t_s"]
        f["frames"].create_dataset("t_s", data=np.array([b"x"] * n))
    variant("t_s_of_strings", string_time)

    def zero_arm(f):
        j = json.loads(f["skeleton"].attrs["json"].decode())
        j["upper_arm_length"] = [0.0, 0.0]
        del f["skeleton"].attrs["json"]
        f["skeleton"].attrs.create("json", np.bytes_(json.dumps(j)))
    variant("zero_length_arm", zero_arm)

    def pik_forever(f):
        j = json.loads(f["settings"].attrs["pik"].decode())
        j["steps"] = 2147483647
        j["cold_start_steps"] = 2147483647
        j["tolerance"] = 0
        del f["settings"].attrs["pik"]
        f["settings"].attrs.create("pik", np.bytes_(json.dumps(j)))
    variant("pik_steps_2147483647", pik_forever)

    def deep_scene(f):
        del f["scene"].attrs["json"]
        f["scene"].attrs.create("json", np.bytes_("[" * 100000 + "]" * 100000))
    variant("scene_json_nested_100k", deep_scene)

    def damaged_analysis(f):
        del f["analyses/a/analytic/p_W"]
    variant("analysis_missing_dataset", damaged_analysis)

    def newer_version(f):
        f.attrs["format_version"] = np.int64(99)
    variant("format_version_99", newer_version)
    return out


def truncations(base, work, count):
    size = os.path.getsize(base)
    rng = random.Random(20)
    offsets = sorted(set([0, 8, 48, 512, 4096] + [rng.randrange(1, size) for _ in range(count - 5)]))
    for off in offsets:
        path = os.path.join(work, f"trunc_{off}.h5")
        with open(base, "rb") as f:
            data = f.read(off)
        with open(path, "wb") as f:
            f.write(data)
        yield f"truncated at {off} of {size}", path


def byte_flips(base, work, count):
    size = os.path.getsize(base)
    rng = random.Random(21)
    with open(base, "rb") as f:
        original = f.read()
    for k in range(count):
        off = rng.randrange(0, size)
        data = bytearray(original)
        data[off] ^= 1 << rng.randrange(8)
        path = os.path.join(work, f"flip_{k}.h5")
        with open(path, "wb") as f:
            f.write(data)
        yield f"bit flipped at {off}", path


def session_trials(cli, work, table, truncation_count, flip_count):
    base = make_base_session(cli, work)
    commands = session_commands(cli, base, work)
    reference = {}
    for name, (cmd, copy) in commands.items():
        r = run_session_command(cmd, copy, base)
        if r.code != 0:
            sys.exit(f"{name} fails on the intact session: {r.err}")
        reference[name] = normalise(r.out, [base, base + ".rw.h5"])

    def over_commands(kind, what, path, damaged):
        for name, (cmd, copy) in session_commands(cli, path, work).items():
            r = run_session_command(cmd, copy, path)
            outcome = classify_damaged(r, reference[name], [path, path + ".rw.h5"]) if damaged else classify_bad(r)
            table.add(kind, outcome, f"{name} {what} -> exit {r.code} signal {r.signal} "
                                     f"{r.seconds:.1f} s: {r.err.strip()[-200:]}")

    for what, path in truncations(base, work, truncation_count):
        over_commands("session truncations x 4 commands", what, path, True)
        os.remove(path)
    for what, path in byte_flips(base, work, flip_count):
        over_commands("session byte flips x 4 commands", what, path, True)
        os.remove(path)
    for name, path in crafted_sessions(base, work).items():
        usable = STILL_USABLE.get(name, set())
        for command, (cmd, copy) in session_commands(cli, path, work).items():
            r = run_session_command(cmd, copy, path)
            outcome = classify_bad(r)
            if outcome == "silent-wrong" and command in usable:
                outcome = "clean"  # this command does not use the crafted part, or warns about it
            table.add("crafted HDF5 sessions x 4 commands", outcome, f"{command} {name} -> {describe(r)}")
        if name in VISION_ONLY:  # the damage is in the images: only a vision rerun reads them
            r = run([cli, "reanalyze", path, "--name", "v", "--vision"])
            table.add("crafted HDF5 sessions x 4 commands", classify_bad(r), f"reanalyze --vision {name} -> {describe(r)}")
    special = special_files(work)
    for name, path in special.items():
        over_commands("session path not a file x 4 commands", name, path, False)


def special_files(work):
    d = os.path.join(work, "special")
    os.makedirs(d, exist_ok=True)
    fifo = os.path.join(d, "fifo")
    if not os.path.exists(fifo):
        os.mkfifo(fifo)
    empty = os.path.join(d, "empty")
    open(empty, "w").close()
    return {"directory": d, "fifo": fifo, "empty file": empty, "missing": os.path.join(d, "missing")}


# ---------------------------------------------------------------- corpus: text readers


def bvh_corpus(work):
    good = open(os.path.join(SHARED, "data", "bvh", "cmu_115_02.bvh")).read()
    head, motion = good.split("MOTION", 1)
    frames = motion.strip().splitlines()[2:40]
    small = head + "MOTION\nFrames: %d\nFrame Time: 0.0333333\n" % len(frames) + "\n".join(frames) + "\n"
    out = {}
    rng = random.Random(22)
    for k in range(40):
        cut = rng.randrange(0, len(small))
        out[f"truncated at {cut}"] = small[:cut]
    for k in range(30):
        data = list(small)
        for _ in range(3):
            i = rng.randrange(len(data))
            data[i] = rng.choice("{}0123456789.-eE \nJOINTEndSite")
        out[f"chars changed #{k}"] = "".join(data)
    out["100000 joints deep"] = ("HIERARCHY\nROOT Hips\n{\nOFFSET 0 0 0\nCHANNELS 3 Xposition Yposition Zposition\n"
                                 + "JOINT j\n{\nOFFSET 0 1 0\nCHANNELS 0\n" * 100000 + "}\n" * 100001
                                 + "MOTION\nFrames: 1\nFrame Time: 0.03\n0 0 0\n")
    out["Frames: 1e9"] = small.replace("Frames: %d" % len(frames), "Frames: 1000000000")
    out["Frame Time: 1e300"] = small.replace("Frame Time: 0.0333333", "Frame Time: 1e300")
    out["Frame Time: 1e-300"] = small.replace("Frame Time: 0.0333333", "Frame Time: 1e-300")
    lines = small.split("\n")
    motion_at = lines.index("MOTION")
    first = lines[motion_at + 3].split()
    out["root at 1e300"] = "\n".join(lines[:motion_at + 3] + [" ".join(["1e300"] * 3 + first[3:])]
                                     + lines[motion_at + 4:])
    out["root at 1e7"] = "\n".join(lines[:motion_at + 3] + [" ".join(["1e7"] * 3 + first[3:])]
                                   + lines[motion_at + 4:])
    out["NaN value"] = "\n".join(lines[:motion_at + 3] + [" ".join(["nan"] + first[1:])] + lines[motion_at + 4:])
    out["CHANNELS 7"] = small.replace("CHANNELS 6", "CHANNELS 7", 1)
    out["binary garbage"] = "".join(chr(rng.randrange(1, 256)) for _ in range(4000))
    out["empty"] = ""
    return out


def scene_corpus(work):
    meshes = os.path.join(work, "scene_meshes")
    os.makedirs(meshes, exist_ok=True)
    with open(os.path.join(meshes, "box_mm.obj"), "w") as f:  # a 200 mm box in millimetres
        f.write("v 0 0 0\nv 200 0 0\nv 200 200 0\nv 0 200 0\nv 0 0 200\nf 1 2 3\nf 1 3 4\nf 1 2 5\n")
    fifo = os.path.join(meshes, "fifo.obj")
    if not os.path.exists(fifo):
        os.mkfifo(fifo)
    os.makedirs(os.path.join(meshes, "dir.obj"), exist_ok=True)
    ok = {"reachlab_scene": 1, "name": "s", "obstacles": [
        {"name": "b", "type": "box", "position": [0.5, 0, 1], "size": [0.2, 0.2, 0.2]}]}
    text = json.dumps(ok)
    out = {}
    rng = random.Random(23)
    for k in range(20):
        cut = rng.randrange(0, len(text))
        out[f"truncated at {cut}"] = text[:cut]
    for k in range(15):
        data = list(text)
        i = rng.randrange(len(data))
        data[i] = rng.choice('{}[]",:0123456789e-')
        out[f"char changed #{k}"] = "".join(data)

    def with_obstacle(o):
        return json.dumps(dict(ok, obstacles=[o]))
    out["100k nested arrays"] = '{"reachlab_scene": 1, "name": "s", "obstacles": ' + "[" * 100000 + "]" * 100000 + "}"
    out["100k targets"] = json.dumps(dict(ok, targets=[{"name": f"t{i}", "position": [0.5, 0, 1]}
                                                       for i in range(100000)]))
    out["mesh in mm without scale"] = with_obstacle({"name": "m", "type": "mesh", "file": "scene_meshes/box_mm.obj",
                                                     "position": [0.5, 0, 1]})
    out["mesh is a FIFO"] = with_obstacle({"name": "m", "type": "mesh", "file": "scene_meshes/fifo.obj",
                                           "position": [0.5, 0, 1]})
    out["mesh is a directory"] = with_obstacle({"name": "m", "type": "mesh", "file": "scene_meshes/dir.obj",
                                                "position": [0.5, 0, 1]})
    out["size 1e400"] = text.replace("0.2, 0.2, 0.2", "1e400, 0.2, 0.2")
    out["size is a string"] = text.replace("[0.2, 0.2, 0.2]", '"big"')
    out["position NaN"] = text.replace("[0.5, 0, 1]", "[NaN, 0, 1]")
    return out


CALIBRATION = None


def calibration_corpus(work, cli):
    global CALIBRATION
    folder = os.path.join(work, "rig")
    r = run([cli, "synth", "--motion", "imaginary-box", "--seconds", "0.1", "--resolution", "160x120",
             "--out", folder], timeout=120)
    if r.code != 0:
        sys.exit("cannot render the calibration images: " + r.err)
    text = open(os.path.join(folder, "rig_calibration.yml")).read()
    CALIBRATION = folder
    out = {}
    rng = random.Random(24)
    for k in range(25):
        cut = rng.randrange(0, len(text))
        out[f"truncated at {cut}"] = text[:cut]
    for k in range(20):
        data = list(text)
        i = rng.randrange(len(data))
        data[i] = rng.choice("[]{}:-0123456789.e \n")
        out[f"char changed #{k}"] = "".join(data)
    out["image_width 2000000000"] = text.replace("image_width: 160", "image_width: 2000000000")
    out["deep flow nesting"] = text + "deep: " + "[" * 100000 + "]" * 100000 + "\n"
    out["deep block nesting"] = text + "deep:\n" + "".join("  " * i + "- \n" for i in range(2000))
    out["NaN in M1"] = text.replace("data: [", "data: [ .nan,", 1)
    out["empty"] = ""
    return out


def write_corpus(work, kind, corpus, suffix):
    folder = os.path.join(work, kind)
    os.makedirs(folder, exist_ok=True)
    paths = {}
    for i, (name, text) in enumerate(corpus.items()):
        path = os.path.join(folder, f"{i:03d}{suffix}")
        with open(path, "w", encoding="latin-1") as f:
            f.write(text)
        paths[name] = path
    return paths


def text_reader_trials(cli, work, table):
    special = special_files(work)
    bvh = write_corpus(work, "bvh", bvh_corpus(work), ".bvh")
    bvh.update({"path is " + k: v for k, v in special.items()})
    for name, path in bvh.items():
        for cmd in ([cli, "synth", "--motion", path, "--seconds", "0.2", "--resolution", "160x120",
                     "--out", os.path.join(work, "bvh_out")],
                    [cli, "collide", "--motion", path, "--seconds", "0.2", "--resolution", "160x120"]):
            r = run(cmd)
            table.add("BVH (synth, collide)", classify_text(r, name), f"{cmd[1]} {name}: {describe(r)}")
    scenes = write_corpus(work, "scenes", scene_corpus(work), ".json")
    scenes.update({"path is " + k: v for k, v in special.items()})
    for name, path in scenes.items():
        # Relative mesh paths resolve against the scene's folder: put the corpus next to its meshes.
        target = os.path.join(work, os.path.basename(path)) if os.path.dirname(path).endswith("scenes") else path
        if target != path:
            shutil.copyfile(path, target)
        cmd = [cli, "collide", "--motion", "imaginary-box", "--seconds", "0.2", "--resolution", "160x120",
               "--scene", target]
        r = run(cmd)
        table.add("scene JSON (collide)", classify_text(r, name), f"{name}: {describe(r)}")
    calib = write_corpus(work, "calibrations", calibration_corpus(work, cli), ".yml")
    calib.update({"path is " + k: v for k, v in special.items()})
    images = os.path.join(CALIBRATION)
    for name, path in calib.items():
        cmd = [cli, "track", "--source", f"images:{images}/left_*.png,{images}/right_*.png", "--calib", path,
               "--frames", "2"]
        r = run(cmd)
        table.add("calibration files (track)", classify_text(r, name), f"{name}: {describe(r)}")
    maps = {"every point to Hips": "\n".join(f"{p} Hips" for p in (
        "pelvis hip_left hip_right knee_left knee_right ankle_left ankle_right neck head shoulder_left "
        "shoulder_right elbow_left elbow_right wrist_left wrist_right").split()) + "\n",
            "unknown key": "elbow_middle Hips\n", "units -1": "units -1\n", "up equals forward": "up +y\nforward +y\n",
            "binary garbage": "".join(chr(random.Random(25).randrange(1, 256)) for _ in range(2000))}
    map_paths = write_corpus(work, "maps", maps, ".txt")
    map_paths.update({"path is " + k: v for k, v in special.items() if k != "missing"})
    clip = os.path.join(SHARED, "data", "bvh", "cmu_115_02.bvh")
    for name, path in map_paths.items():
        cmd = [cli, "synth", "--motion", clip, "--skeleton-map", path, "--seconds", "0.2", "--resolution",
               "160x120", "--out", os.path.join(work, "map_out")]
        r = run(cmd)
        table.add("skeleton maps (synth)", classify_text(r, name), f"{name}: {describe(r)}")
    settings = {"deep nesting": "[" * 100000 + "]" * 100000, "wrong type": '{"vision": 3}',
                "NaN": '{"tracking": {"lost_after_frames": NaN}}', "huge integer": '{"tracking": {"lost_after_frames": 1e300}}',
                "truncated": '{"tracking": {"lost_af', "unknown field": '{"frobnicate": 1}'}
    setting_paths = write_corpus(work, "settings", settings, ".json")
    setting_paths.update({"path is " + k: v for k, v in special.items()})
    for name, path in setting_paths.items():
        cmd = [cli, "track", "--source", "synth:imaginary-box", "--frames", "2", "--settings", path]
        r = run(cmd)
        table.add("settings JSON (track)", classify_text(r, name), f"{name}: {describe(r)}")


# ---------------------------------------------------------------- recorder faults


def info_frames(cli, path):
    r = run([cli, "--json", "info", path])
    if r.code != 0:
        return None, r
    return json.loads(r.out)["frames"], r


def kill_trials(cli, work, table, count):
    delays = [0.0, 0.0, 0.0, 0.005, 0.01, 0.02, 0.05, 0.1] + [0.2 + 0.4 * k for k in range(max(0, count - 8))]
    print("kill -9 trials: delay_s frames given lost_s", file=sys.stderr)
    for k, delay in enumerate(delays[:count]):
        path = os.path.join(work, f"kill_{k}.h5")
        if os.path.exists(path):
            os.remove(path)
        p = subprocess.Popen([cli, "synth", "--motion", "imaginary-box", "--seconds", "60", "--loop", "--real-time",
                              "--images", "jpeg", "--resolution", "640x480", "--out", path],
                             stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        creating = path + ".creating"  # the writer's name for the file until its metadata is on disk
        while not os.path.exists(creating) and (not os.path.exists(path) or os.path.getsize(path) == 0):
            time.sleep(0.0005)
        t0 = time.time()
        time.sleep(delay)
        p.kill()
        p.wait()
        given = (time.time() - t0) * 30.0
        if not os.path.exists(path):
            # Killed while the file was created: no session appeared, nothing was recorded.
            table.add("kill -9 of the recorder (real time, jpeg 640x480)",
                      "clean" if os.path.exists(creating) else "silent-wrong",
                      f"after {delay:.2f} s neither the session nor {creating} exists")
            print(f"  {delay:6.2f}      - (killed while the file was created: no session, {creating} left)",
                  file=sys.stderr)
            if os.path.exists(creating):
                os.remove(creating)
            continue
        frames, r = info_frames(cli, path)
        if frames is None:
            table.add("kill -9 of the recorder (real time, jpeg 640x480)", classify_bad(r) if r.code != 3 else
                      "silent-wrong", f"after {delay:.2f} s the file does not open: {r.err.strip()}")
            continue
        lost = (given - frames) / 30.0
        print(f"  {delay:6.2f} {frames:6d} {given:7.1f} {lost:6.2f}", file=sys.stderr)
        table.add("kill -9 of the recorder (real time, jpeg 640x480)", "clean" if lost <= 1.0 else "silent-wrong",
                  f"after {delay:.2f} s: {frames} frames of {given:.0f} given, {lost:.2f} s lost")
        os.remove(path)


def disk_full_trials(cli, work, table, count):
    """count trials each: a 24 MiB disk that fills during the recording, one that another process
    fills while the recorder runs (HDF5 may then hit ENOSPC mid-write), and one full at start."""
    if os.geteuid() != 0:
        print("disk-full trials skipped: they need root to mount a tmpfs", file=sys.stderr)
        return
    mount = os.path.join(work, "tmpfs")
    os.makedirs(mount, exist_ok=True)
    kinds = [("disk full during recording (24 MiB tmpfs)", "24m", None),
             ("disk filled by another process while recording (64 MiB tmpfs)", "64m", 1.0),
             ("disk full at start (3 MiB tmpfs, filled)", "3m", 0.0)]
    for kind, size, fill_after in kinds:
        for k in range(count):
            subprocess.run(["mount", "-t", "tmpfs", "-o", "size=" + size, "tmpfs", mount], check=True)
            try:
                disk_full_trial(cli, mount, table, kind, k, fill_after)
            finally:
                subprocess.run(["umount", "-l", mount], check=True)


def fill(folder):
    with open(os.path.join(folder, "filler"), "wb") as f:
        try:
            while True:
                f.write(b"\0" * (1 << 20))
                f.flush()
        except OSError:
            pass


def disk_full_trial(cli, mount, table, kind, k, fill_after):
    path = os.path.join(mount, "s.h5")
    if fill_after == 0.0:
        fill(mount)
    cmd = [cli, "synth", "--motion", "imaginary-box", "--seconds", "30", "--loop", "--images", "jpeg",
           "--resolution", "640x480", "--out", path] + (["--real-time"] if k % 2 else [])
    t0 = time.time()
    p = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    if fill_after:
        # Fill only once the recording runs (the file exists): on a loaded machine the recorder
        # may take longer than fill_after to start, and would then rightly refuse the full disk.
        while p.poll() is None and not os.path.exists(path):
            time.sleep(0.01)
        time.sleep(fill_after + 0.37 * k)
        fill(mount)
    try:
        out, err = p.communicate(timeout=90)
    except subprocess.TimeoutExpired:
        p.kill()
        p.communicate()
        table.add(kind, "hang", f"trial {k}")
        return
    err = err.decode(errors="replace")
    code = p.returncode
    what = f"trial {k} ({time.time() - t0:.1f} s): exit {code}: {err.strip()[-160:]}"
    if code < 0 or code in (134, 139):
        table.add(kind, "crash", what)
    elif code == 0:
        table.add(kind, "silent-wrong", what + " (exit 0 although the disk is full)")
    elif "disk" not in err and "space" not in err:
        table.add(kind, "wrong exit", what + " (the message does not say the disk is full)")
    elif not os.path.exists(path):
        table.add(kind, "clean" if fill_after == 0.0 else "silent-wrong", what + " (no file)")
    else:
        frames, info = info_frames(cli, path)
        if frames is None:
            table.add(kind, "silent-wrong", what + f" (the file does not open: {info.err.strip()[-160:]})")
        elif fill_after != 0.0 and frames == 0:
            table.add(kind, "silent-wrong", what + " (0 frames kept)")
        else:
            table.add(kind, "clean", what + f" ({frames} frames kept)")


SHARED = None


def main():
    global SHARED
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("cli")
    parser.add_argument("--work", default="/tmp/reachlab_fault_trials")
    parser.add_argument("--shared", default=os.path.join(os.path.dirname(__file__), "..", "..", "shared"))
    parser.add_argument("--only", choices=["sessions", "readers", "kill", "disk"], action="append")
    parser.add_argument("--truncations", type=int, default=50)
    parser.add_argument("--flips", type=int, default=60)
    parser.add_argument("--kills", type=int, default=20)
    parser.add_argument("--disk", type=int, default=8)
    a = parser.parse_args()
    SHARED = os.path.abspath(a.shared)
    cli = os.path.abspath(a.cli)
    os.makedirs(a.work, exist_ok=True)
    only = set(a.only or ["sessions", "readers", "kill", "disk"])
    table = Table()
    if "sessions" in only:
        session_trials(cli, a.work, table, a.truncations, a.flips)
    if "readers" in only:
        text_reader_trials(cli, a.work, table)
    if "kill" in only:
        kill_trials(cli, a.work, table, a.kills)
    if "disk" in only:
        disk_full_trials(cli, a.work, table, a.disk)
    table.print()
    bad = sum(row[c] for row in table.rows.values() for c in ("crash", "hang", "silent-wrong"))
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
