#!/usr/bin/python3
"""Firmware checks and budgets (docs/firmware.md).

  fwcheck.py test     build the -Os firmware and the host tool, then host vs target on recorded
                      states, processor in the loop (Fig. 3.6, Chapter 5 hard start), ELF checks
  fwcheck.py report   the same for -Os and -O2, and the budget table (flash, RAM, stack, instructions)

Exit 0 on success, 1 on a failed check, 77 (ctest SKIP) when the Cortex-M toolchain or QEMU is absent.
"""
import json
import os
import re
import shutil
import subprocess
import sys
import tempfile
import threading

import numpy as np
import yaml

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
BUILD = os.path.join(ROOT, "build")
HOST_BUILD = os.path.join(BUILD, "firmware-host")
TOOLCHAIN = os.path.join(ROOT, "cmake", "toolchains", "cortex-m4f.cmake")
ICOUNT_SHIFT = 7          # 2^7 ns of virtual time per instruction (SysTick resolution 0.31 instruction)
# Host vs target: |target - host| / max_k |host_k| per output channel and controller. Float has
# 2^-24 = 6e-8 relative resolution; newlib's and glibc's sinf/cosf/atan2f/tanhf/atanf differ by an
# ulp or two and the cascade amplifies that (k2'' ~ 1/k1^4), the Cortex-M4 build also fuses
# multiply-adds (vfma) where x86-64 baseline does not. 1e-5 is ~170 ulp of the channel's range.
VECTOR_BOUND = 1e-5
PIL_TOLERANCE = 1e-3
REPLY_WORDS = 7
TARGETS = {"pvtol": (2000, 1024), "cascade6": (6000, None)}  # instructions, stack bytes per update

FORBIDDEN = re.compile(r"^(malloc|free|calloc|realloc|_malloc_r|_free_r|_calloc_r|_realloc_r|_Znw.*|_Zna.*|_Zdl.*|_Zda.*|"
                       r"__aeabi_d.*|__aeabi_[fil]2d|__aeabi_ul2d|__cxa_.*|__gxx_personality.*|_Unwind_.*|__aeabi_unwind_cpp_pr.*|abort)$")


def run(cmd, **kw):
    return subprocess.run(cmd, check=True, text=True, capture_output=True, **kw).stdout


def toolchain_present():
    return all(shutil.which(t) for t in ("arm-none-eabi-g++", "arm-none-eabi-objdump", "qemu-system-arm"))


def build(opt):
    bdir = os.path.join(BUILD, "firmware" if opt == "-Os" else "firmware" + opt)
    if not os.path.exists(os.path.join(bdir, "build.ninja")):
        run(["cmake", "-S", os.path.join(ROOT, "firmware"), "-B", bdir, "-G", "Ninja",
             f"-DCMAKE_TOOLCHAIN_FILE={TOOLCHAIN}", f"-DVTOLKIT_FW_OPT={opt}"])
    run(["cmake", "--build", bdir, "-j", "2"])
    return bdir


def build_host():
    if not os.path.exists(os.path.join(HOST_BUILD, "build.ninja")):
        run(["cmake", "-S", os.path.join(ROOT, "firmware", "host"), "-B", HOST_BUILD, "-G", "Ninja",
             "-DCMAKE_BUILD_TYPE=Release"])
    run(["cmake", "--build", HOST_BUILD, "-j", "2"])
    return os.path.join(HOST_BUILD, "fw_host")


def qemu_cmd(elf, *args):
    sh = ",".join(["enable=on", "target=native", "arg=fw_image"] + [f"arg={a}" for a in args])
    return ["qemu-system-arm", "-M", "mps2-an386", "-nographic", "-monitor", "none", "-serial", "none",
            "-icount", f"shift={ICOUNT_SHIFT},align=off,sleep=off", "-semihosting-config", sh, "-kernel", elf]


def update_ids(cmd_path):
    w = np.fromfile(cmd_path, dtype="<i4")
    i, ids = 0, []
    while w[i] != 0:
        op = w[i]
        if op == 3:
            ids.append(w[i + 1])
        i += {1: 2 + 24, 2: 2 + 13, 3: 2 + 1 + 13}[op]
    return np.array(ids)


def host_vs_target(fw_host, bdir, names, work):
    """Every controller on states recorded along host runs: the target's outputs against the host's."""
    cmd = os.path.join(work, "vectors.cmd")
    run([fw_host, "vectors", cmd])
    run([fw_host, "run", cmd, os.path.join(work, "host.rep")])
    out = subprocess.run(qemu_cmd(os.path.join(bdir, "fw_image.elf"), cmd, os.path.join(work, "target.rep")),
                         text=True, capture_output=True, timeout=600)
    if out.returncode != 0:
        raise RuntimeError(f"target image failed (status {out.returncode}): {out.stdout}{out.stderr}")
    calibration = [l for l in out.stdout.splitlines() if "calibration" in l]
    h = np.fromfile(os.path.join(work, "host.rep"), dtype="<u4").reshape(-1, REPLY_WORDS)
    t = np.fromfile(os.path.join(work, "target.rep"), dtype="<u4").reshape(-1, REPLY_WORDS)
    ids = update_ids(cmd)
    if h.shape != t.shape or len(ids) != len(h):
        raise RuntimeError(f"reply counts differ: host {h.shape}, target {t.shape}, updates {len(ids)}")
    hf, tf = h[:, 1:5].copy().view("<f4"), t[:, 1:5].copy().view("<f4")
    rows = {}
    for cid, name in enumerate(names):
        m = ids == cid
        scale = np.abs(hf[m]).max(axis=0)
        d = np.abs(hf[m].astype(np.float64) - tf[m])
        used = scale > 0
        rel = float((d[:, used] / scale[used]).max())
        rows[name] = {"updates": int(m.sum()), "ok_mismatch": int((h[m, 0] != t[m, 0]).sum()), "max_rel": rel,
                      "insns_max": int(t[m, 5].max()), "insns_mean": float(t[m, 5].mean()),
                      "stack_measured": int(t[m, 6].max())}
    return rows, calibration


# ---- static analysis of the ELF ---------------------------------------------------------------
FUNC = re.compile(r"^([0-9a-f]+) <(.+)>:$")
INSN = re.compile(r"^\s+([0-9a-f]+):\s+(\S+)\s*(.*)$")
REGS = re.compile(r"\{([^}]*)\}")


def reg_count(text):
    n = 0
    for part in REGS.search(text).group(1).split(","):
        part = part.strip()
        if "-" in part:
            a, b = part.split("-")
            n += int(re.sub(r"\D", "", b)) - int(re.sub(r"\D", "", a)) + 1
        elif part:
            n += 1
    return n


def analyse_elf(elf):
    """Per function: stack bytes its body can push (sum of push/vpush/sub sp: an upper bound), its
    direct callees (bl and tail-call b to another function), whether it calls through a register."""
    funcs, cur = {}, None
    for line in run(["arm-none-eabi-objdump", "-d", "--no-show-raw-insn", elf]).splitlines():
        m = FUNC.match(line)
        if m:
            cur = funcs.setdefault(m.group(2), {"frame": 0, "calls": set(), "indirect": False, "dynamic": False})
            continue
        m = INSN.match(line)
        if not m or cur is None:
            continue
        op, args = m.group(2), m.group(3)
        if op in ("push", "push.w", "stmdb", "stmdb.w") and (op.startswith("push") or args.startswith("sp!")):
            cur["frame"] += 4 * reg_count(args)
        elif op == "vpush":
            cur["frame"] += (8 if "{d" in args else 4) * reg_count(args)
        elif op in ("sub", "sub.w", "subw") and re.match(r"sp, (sp, )?#", args):
            cur["frame"] += int(re.search(r"#(\d+)", args).group(1))
        elif op in ("sub", "sub.w") and args.startswith("sp,"):
            cur["dynamic"] = True
        elif op in ("bl", "b", "b.w", "b.n") or op.startswith("b") and "<" in args and len(op) <= 5:
            t = re.search(r"<([^>+]+)(\+0x[0-9a-f]+)?>", args)
            if t and not t.group(2) and op in ("bl", "b", "b.w", "b.n"):
                cur["calls"].add(t.group(1))
        if op in ("blx", "bx") and not args.startswith("lr"):
            cur["indirect"] = True
    return funcs


def call_tree(funcs, root):
    """Reachable functions and the worst-case stack along the call graph from root."""
    memo, reach, issues = {}, set(), []

    def worst(f, stack):
        if f in stack:
            issues.append(f"recursion through {f}")
            return 0
        if f in memo:
            return memo[f]
        reach.add(f)
        info = funcs.get(f)
        if info is None:
            issues.append(f"no code for {f}")
            return 0
        if info["indirect"]:
            issues.append(f"indirect call in {f}")
        if info["dynamic"]:
            issues.append(f"dynamic stack in {f}")
        w = info["frame"] + max([worst(c, stack | {f}) for c in info["calls"]] or [0])
        memo[f] = w
        return w

    return worst(root, frozenset()), reach, issues


def symbol_sizes(elf):
    sizes = {}
    for line in run(["arm-none-eabi-nm", "-S", elf]).splitlines():
        p = line.split()
        if len(p) == 4:
            sizes.setdefault(p[3], (int(p[1], 16), p[2]))
    return sizes


def su_frames(bdir):
    """-fstack-usage of the controller objects: {function text: (bytes, qualifier)}."""
    out = {}
    for d, _, files in os.walk(bdir):
        for f in files:
            if f.endswith(".su"):
                for line in open(os.path.join(d, f)):
                    parts = line.rstrip("\n").split("\t")
                    if len(parts) == 3:
                        out[parts[0]] = (int(parts[1]), parts[2])
    return out


def elf_checks(bdir, names):
    elf = os.path.join(bdir, "fw_image.elf")
    funcs, sizes, su = analyse_elf(elf), symbol_sizes(elf), su_frames(bdir)
    rows, failures = {}, []
    for name in names:
        root = f"vtk_fw_update_{name}"
        stack, reach, issues = call_tree(funcs, root)
        bad = sorted(f for f in reach if FORBIDDEN.match(f))
        if bad:
            failures.append(f"{name}: the update path reaches {', '.join(bad)}")
        for i in issues:
            failures.append(f"{name}: {i}")
        su_root = [v for k, v in su.items() if f":{root}(" in k or k.endswith(f":{root}")]
        if su_root and su_root[0][0] != funcs[root]["frame"]:
            failures.append(f"{name}: stack frame of {root} from the disassembly ({funcs[root]['frame']} B) differs from -fstack-usage ({su_root[0][0]} B)")
        flash = sum(sizes.get(f, (0, ""))[0] for f in reach)
        inst = f"vtk_fw_instance_{name}"
        ram = sizes.get(f"_ZN7vtolkit2fw{len(inst)}{inst}E", (0, ""))[0]
        if not ram:
            failures.append(f"{name}: no controller instance {inst} in the image")
        libm = sorted(f for f in reach if not f.startswith(("_Z", "vtk_fw")))
        rows[name] = {"stack_static": stack, "flash": flash, "ram": ram, "functions": len(reach), "libm": libm}
    dyn = [k for k, v in su.items() if v[1] != "static"]
    if dyn:
        failures.append(f"-fstack-usage reports non-static frames: {dyn[:3]}")
    # exception tables: no personality routine, and no unwind entry of any controller function
    unwind = run(["arm-none-eabi-readelf", "-u", elf])
    if re.search(r"personality|__gxx|__aeabi_unwind_cpp_pr[12]", unwind):
        failures.append("the image references a C++ exception personality routine")
    ctl_entries = [l for l in unwind.splitlines() if re.search(r"vtk_fw|vtolkit|Eigen", l)]
    if ctl_entries:
        failures.append(f"unwind entries for controller code: {ctl_entries[:3]}")
    sections = run(["arm-none-eabi-objdump", "-h", elf])
    extab = re.search(r"\.ARM\.extab\s+([0-9a-f]+)", sections)
    if extab and int(extab.group(1), 16) != 0:
        failures.append(".ARM.extab is not empty")
    exidx = re.search(r"\.ARM\.exidx\s+([0-9a-f]+)", sections)
    image = run(["arm-none-eabi-size", elf]).splitlines()[1].split()
    info = {"image_text": int(image[0]), "image_data": int(image[1]), "image_bss": int(image[2]),
            "exidx_bytes": int(exidx.group(1), 16) if exidx else 0,
            "exidx_functions": re.findall(r"<([^>]+)>: 0x1 \[cantunwind\]|<([^>]+)>", unwind)}
    return rows, failures, info


# ---- processor in the loop --------------------------------------------------------------------
def pvtol_args(path):
    s = yaml.safe_load(open(path))
    c, m, x = s["controller"], s["model"], s["initial_state"]
    law = {"conventional": "conventional", "modified": "modified", "modified-nonnegative": "modified_nonneg",
           "weighted": "weighted", "weighted-nonnegative": "weighted_nonneg"}[c["thrust_law"]]
    name = f"pvtol_{law}_{c['virtual_control']}"
    kv = [f"{k}={v}" for k, v in c["gains"].items()] + [f"gravity={m['gravity']}", f"epsilon={m['epsilon']}"]
    state = [x.get(k, 0.0) for k in ("lambda_x", "sigma_x", "lambda_y", "sigma_y", "theta", "omega")]
    return name, kv + ["state=" + ",".join(map(str, state)), f"duration={s['simulation']['duration']}"]


def cascade6_args(path):
    s = yaml.safe_load(open(path))
    c, m, x = s["controller"], s["model"], s["initial_state"]
    law = {"conventional": "conventional", "modified": "modified", "modified-nonnegative": "modified_nonneg",
           "weighted": "weighted", "weighted-nonnegative": "weighted_nonneg"}[c["thrust_law"]]
    assert c.get("attitude_error", "sphere") == "sphere" and c["reference"]["type"] == "constant"
    name = f"cascade6_{law}_{c['virtual_control']}"
    pos = c["reference"]["position"]
    kv = [f"{k}={v}" for k, v in c["gains"].items()] + [
        f"gravity={m['gravity']}", f"mass={m['mass']}", f"Ixx={m['inertia']['xx']}", f"Izz={m['inertia']['zz']}",
        f"eccentricity={m['eccentricity']}", f"yaw_damping={c['yaw_damping']}",
        f"ref_x={pos['x']}", f"ref_y={pos['y']}", f"ref_z={pos['z']}"]
    keys = ("lambda_x", "lambda_y", "lambda_z", "sigma_x", "sigma_y", "sigma_z", "roll", "pitch", "yaw",
            "omega_x", "omega_y", "omega_z")
    state = [x.get(k, 0.0) for k in keys]
    return name, kv + ["state=" + ",".join(map(str, state)), f"duration={s['simulation']['duration']}"]


def pil(fw_host, bdir, name, kv, work):
    to, frm = os.path.join(work, f"{name}.to"), os.path.join(work, f"{name}.from")
    for p in (to, frm):
        if os.path.exists(p):
            os.unlink(p)
        os.mkfifo(p)
    target = subprocess.Popen(qemu_cmd(os.path.join(bdir, "fw_image.elf"), to, frm), text=True,
                              stdout=subprocess.PIPE, stderr=subprocess.STDOUT)
    host = subprocess.run([fw_host, "pil", name, to, frm, f"tolerance={PIL_TOLERANCE}"] + kv, text=True,
                          capture_output=True, timeout=600)
    try:
        tout, _ = target.communicate(timeout=60)
    except subprocess.TimeoutExpired:
        target.kill()
        tout, _ = target.communicate()
    return host.returncode == 0 and target.returncode == 0, host.stdout + host.stderr, tout


def check(opt, fw_host, names, report):
    bdir = build(opt)
    work = os.path.join(bdir, "checks")
    os.makedirs(work, exist_ok=True)
    failures = []
    vec, calibration = host_vs_target(fw_host, bdir, names, work)
    print(f"[{opt}] {calibration[0] if calibration else 'no calibration line'}")
    worst = max(vec.values(), key=lambda r: r["max_rel"])
    for n, r in vec.items():
        if r["max_rel"] > VECTOR_BOUND or r["ok_mismatch"]:
            failures.append(f"host vs target {n}: max relative difference {r['max_rel']:.3g} (bound {VECTOR_BOUND:g}), "
                            f"{r['ok_mismatch']} ok-flag mismatches")
    print(f"[{opt}] host vs target: {sum(r['updates'] for r in vec.values())} updates of {len(names)} controllers, "
          f"max |target - host| / range = {worst['max_rel']:.3g} (bound {VECTOR_BOUND:g})")
    static, elf_fail, info = elf_checks(bdir, names)
    failures += elf_fail
    print(f"[{opt}] ELF: image text {info['image_text']} B, data {info['image_data']} B, bss {info['image_bss']} B; "
          f"update paths free of malloc/free, exceptions, __aeabi_d*: {'yes' if not elf_fail else 'NO'}")
    for n in names:
        if static[n]["stack_static"] < vec[n]["stack_measured"]:
            failures.append(f"{n}: static stack {static[n]['stack_static']} B below the measured {vec[n]['stack_measured']} B")
    if not report:
        scenarios = [(pvtol_args, "scenarios/thesis/fig3_6.yaml", []),
                     (pvtol_args, "scenarios/thesis/fig3_6.yaml", ["conventional"]),
                     (cascade6_args, "scenarios/chapter5/hard_start.yaml", [])]
        for fn, path, variant in scenarios:
            name, kv = fn(os.path.join(ROOT, path))
            if variant:
                name = re.sub(r"pvtol_[a-z_]+?_(plain|saturated|dynamic)$", rf"pvtol_{variant[0]}_\1", name)
            ok, text, tout = pil(fw_host, bdir, name, kv, work)
            print(f"[{opt}] PIL {path} ({name}):\n{text.rstrip()}")
            if not ok:
                failures.append(f"PIL {path} {name} failed:\n{text}\n{tout}")
    return vec, static, info, failures


def table(results, names):
    lines = ["| controller | flash B -Os / -O2 | RAM B | stack B static -Os / -O2 | stack B measured -Os / -O2 "
             "| instructions max -Os / -O2 | instructions mean -Os / -O2 |",
             "|---|---|---|---|---|---|---|"]
    a, b = results["-Os"], results["-O2"]
    for n in names:
        lines.append(f"| {n} | {a[1][n]['flash']} / {b[1][n]['flash']} | {a[1][n]['ram']} | "
                     f"{a[1][n]['stack_static']} / {b[1][n]['stack_static']} | "
                     f"{a[0][n]['stack_measured']} / {b[0][n]['stack_measured']} | "
                     f"{a[0][n]['insns_max']} / {b[0][n]['insns_max']} | "
                     f"{a[0][n]['insns_mean']:.0f} / {b[0][n]['insns_mean']:.0f} |")
    return "\n".join(lines)


def main():
    mode = sys.argv[1] if len(sys.argv) > 1 else "test"
    if not toolchain_present():
        print("SKIP firmware checks: arm-none-eabi-g++ / qemu-system-arm not found (scripts/install-deps.sh installs "
              "gcc-arm-none-eabi, libnewlib-arm-none-eabi, libstdc++-arm-none-eabi-newlib, qemu-system-arm)")
        return 77
    fw_host = build_host()
    names = run([fw_host, "names"]).split()
    results, failures = {}, []
    for opt in (["-Os", "-O2"] if mode == "report" else ["-Os"]):
        vec, static, info, fail = check(opt, fw_host, names, mode == "report")
        results[opt] = (vec, static, info)
        failures += fail
    if mode == "report":
        print()
        print(table(results, names))
        print()
        for opt in ("-Os", "-O2"):
            for fam, (insn_t, stack_t) in TARGETS.items():
                fam_names = [n for n in names if n.startswith(fam)]
                over = [n for n in fam_names if results[opt][0][n]["insns_max"] > insn_t or
                        (stack_t and results[opt][1][n]["stack_static"] > stack_t)]
                print(f"{opt} {fam}: target <= {insn_t} instructions" + (f", <= {stack_t} B static stack" if stack_t else "") +
                      f" per update: {len(fam_names) - len(over)} of {len(fam_names)} within"
                      + (f"; over: {', '.join(over)}" if over else ""))
        libm = sorted({f for s in results["-Os"][1].values() for f in s["libm"]})
        print(f"library functions on the update paths: {', '.join(libm)}")
    for f in failures:
        print("FAIL:", f)
    print("firmware checks:", "FAILED" if failures else "passed")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
