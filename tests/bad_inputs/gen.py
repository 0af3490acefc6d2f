#!/usr/bin/env python3
"""Writes the bad-input corpus: files/ (small inputs) and cases.toml (the manifest).

Run from anywhere: `python3 tests/bad_inputs/gen.py [path/to/hatbox]`. Standard library only.
The files are deterministic (fixed seeds). The hatbox binary, when given, is used once to turn
a tiny .hdr into a tiled, RLE-compressed .exr as hatbox itself writes them (ok_tiled.exr); the
other .exr files are written here (exr_writer.py: scanline, uncompressed).

Every case states the CORRECT behaviour (issue 10), not necessarily today's: exit 2 for bad
input with a message naming the file and the place; exit 1 for a measured failure (a NaN, too
few directions to conclude); exit 0 when every gate held. `tests/bad_inputs.rs` runs them.
Edit this script, not cases.toml, and rerun it.
"""
import json
import math
import os
import random
import struct
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import exr_writer  # noqa: E402

FILES = os.path.join(HERE, "files")
CASES = []
NAMES = set()


def case(group, name, args, exit, frags=(), any_of=(), **opt):
    """One case. exit: int or list. frags: all must appear (case-insensitive) in stderr+stdout;
    any_of: at least one must. opt: stdin, stdin_cmd, stdout ('devfull' | 'closed-pipe'),
    symlinks [[target, name-in-tmp]], fifo {name, from}, timeout_s, mem_mib, note."""
    assert name not in NAMES, name
    NAMES.add(name)
    c = {"name": name, "group": group, "args": list(args),
         "exit": exit if isinstance(exit, list) else [exit],
         "fragments": list(frags), "any_of": list(any_of)}
    c.update(opt)
    CASES.append(c)


def write(rel, data):
    p = os.path.join(FILES, rel)
    os.makedirs(os.path.dirname(p), exist_ok=True)
    if isinstance(data, str):
        data = data.encode("utf-8")
    with open(p, "wb") as f:
        f.write(data)
    return "{files}/" + rel


def dirs(n, seed=1):
    r = random.Random(seed)
    out = []
    while len(out) < n:
        x, y, z = r.gauss(0, 1), r.gauss(0, 1), r.gauss(0, 1)
        m = math.sqrt(x * x + y * y + z * z)
        if m > 1e-9:
            out.append((x / m, y / m, z / m))
    return out


N = 1000
D = dirs(N)
F4 = b"".join(struct.pack("<3f", *v) for v in D)
F8 = b"".join(struct.pack("<3d", *v) for v in D)
F4BE = b"".join(struct.pack(">3f", *v) for v in D)
F8_FORTRAN = b"".join(struct.pack("<d", D[i][c]) for c in range(3) for i in range(N))


def npy_header(h, ver=1, align=True, length=None):
    pre = 10 if ver == 1 else 12
    if isinstance(h, str):
        h = h.encode("latin-1")
    if align:
        while (pre + len(h) + 1) % 64:
            h += b" "
        h += b"\n"
    ln = len(h) if length is None else length
    lb = struct.pack("<H", ln) if ver == 1 else struct.pack("<I", ln)
    return b"\x93NUMPY" + bytes([ver, 0]) + lb + h


def hdict(descr="'<f4'", fortran="False", shape="(1000, 3)"):
    return "{'descr': %s, 'fortran_order': %s, 'shape': %s, }" % (descr, fortran, shape)


def npy(descr="<f4", shape="(1000, 3)", data=F4, fortran=False, ver=1):
    return npy_header(hdict("'%s'" % descr, "True" if fortran else "False", shape), ver) + data


F4S = F4[:1200]


def small(**kw):
    """A 100-row npy: the body of the cases whose header or size is what is wrong."""
    kw.setdefault("shape", "(100, 3)")
    kw.setdefault("data", F4S)
    return npy(**kw)


def chk(path, expect="uniform", *extra):
    return ["check", "--samples", path, "--expect", expect, *extra]


TOO_FEW = ["too few", "inconclusive"]
NONFINITE = ["non-finite", "nan", "not finite"]


# ---------------------------------------------------------------- check: npy
def npy_cases():
    g = "check-npy"
    ok = write("npy/ok_f4.npy", npy())
    case(g, "npy-control-valid-f4", chk(ok), 0, note="control: a valid file passes")
    p = write("npy/ok_f8_columns.npy", npy("<f8", data=F8_FORTRAN, fortran=True))
    case(g, "npy-control-fortran-f8", chk(p), 0, note="control")
    p = write("npy/ok_be_f4.npy", npy(">f4", data=F4BE))
    case(g, "npy-control-big-endian", chk(p), 0, note="control")
    p = write("npy/ok_v2.npy", npy(ver=2))
    case(g, "npy-control-version-2", chk(p), 0, note="control")
    p = write("npy/ok_v3.npy", npy(ver=3))
    case(g, "npy-control-version-3", chk(p), 0, note="control")
    p = write("npy/ok_trailing_comma_shape.npy", npy(shape="(1000, 3,)"))
    case(g, "npy-control-shape-trailing-comma", chk(p), 0, note="control")
    h = "{'shape': (1000, 3), 'fortran_order': False, 'descr': '<f4'}"
    p = write("npy/ok_key_order.npy", npy_header(h) + F4)
    case(g, "npy-control-key-order", chk(p), 0, note="control: keys in any order")
    h = '{"descr": "<f4", "fortran_order": False, "shape": (1000, 3)}'
    p = write("npy/double_quoted_keys.npy", npy_header(h) + F4)
    case(g, "npy-double-quoted-keys-accepted", chk(p), [0, 1],
         note="a valid Python dict literal: must be read (issue 10), not refused")
    h = "{'descr':'<f4','fortran_order':False,'shape':(1000,3)}"
    p = write("npy/ok_no_spaces.npy", npy_header(h) + F4)
    case(g, "npy-control-no-spaces", chk(p), 0, note="control")

    # empty and bad magic
    bad = {
        "empty.npy": b"",
        "magic_one_byte.npy": b"\x93",
        "magic_short.npy": b"\x93NUM",
        "magic_only.npy": b"\x93NUMPY",
        "magic_wrong_letter.npy": b"\x93NUMPX\x01\x00" + small()[8:],
        "magic_no_x93.npy": b"NUMPY\x01\x00\x76\x00" + small()[10:],
        "magic_lowercase.npy": b"\x93numpy\x01\x00" + small()[8:],
        "magic_png.npy": b"\x89PNG\r\n\x1a\n" + b"\0" * 64,
        "magic_text.npy": b"0 0 1\n1 0 0\n",
        "magic_zeros.npy": b"\0" * 256,
        "magic_0xff.npy": b"\xff" * 256,
        "magic_zip.npy": b"PK\x03\x04" + b"\0" * 100,
    }
    for fn, data in bad.items():
        p = write("npy/" + fn, data)
        if fn == "empty.npy":
            case(g, "npy-empty", chk(p), 2, [fn], ["empty", "no directions"])
        else:
            case(g, "npy-" + fn[:-4].replace("_", "-"), chk(p), 2, [fn, "byte"],
                 ["magic", "not a .npy", "npy"])
    # versions
    for v, minor in [(0, 0), (4, 0), (255, 0), (1, 1), (2, 7), (3, 255)]:
        body = small()
        data = body[:6] + bytes([v, minor]) + body[8:]
        fn = "version_%d_%d.npy" % (v, minor)
        p = write("npy/" + fn, data)
        case(g, "npy-version-%d.%d" % (v, minor), chk(p), 2, [fn, "version"],
             note="numpy writes only 1.0, 2.0 and 3.0")
    # header lengths
    hl = [
        ("hlen_v1_zero.npy", npy_header(b"", 1, False, 0) + F4, "header"),
        ("hlen_v1_ffff_short.npy", npy_header(hdict(), 1, True, 0xFFFF) + F4[:100], "header"),
        ("hlen_v2_ffffffff.npy", npy_header(hdict(), 2, True, 0xFFFFFFFF) + F4[:100], "header"),
        ("hlen_v3_ffffffff.npy", npy_header(hdict(), 3, True, 0xFFFFFFFF) + F4[:100], "header"),
        ("hlen_v2_7fffffff.npy", npy_header(hdict(), 2, True, 0x7FFFFFFF), "header"),
        ("hlen_v2_256mib.npy", npy_header(hdict(), 2, True, 1 << 28) + b" " * 1000, "header"),
        ("hlen_v1_one_past_file.npy", npy_header(hdict(), 1, True, 119), "header"),
        ("hlen_v1_cut_in_length.npy", b"\x93NUMPY\x01\x00\x76", "header"),
        ("hlen_v2_cut_in_length.npy", b"\x93NUMPY\x02\x00\x76\x00\x00", "header"),
        ("hlen_v1_too_short_for_dict.npy", npy_header(hdict(), 1, True, 20) + F4, "header"),
        ("hlen_v1_too_long_eats_data.npy", npy_header(hdict(), 1, True, 118 + 24) + F4, "header"),
    ]
    for fn, data, _ in hl:
        p = write("npy/" + fn, data)
        case(g, "npy-" + fn[:-4].replace("_", "-"), chk(p), 2, [fn], ["header", "byte"],
             note="must not allocate the claimed length up front")
    # header content: not a dict
    hdrs = {
        "hdr_spaces_only.npy": " " * 50,
        "hdr_not_dict.npy": "['<f4', False, (100, 3)]",
        "hdr_unclosed_brace.npy": "{'descr': '<f4', 'fortran_order': False, 'shape': (100, 3), ",
        "hdr_unclosed_tuple.npy": "{'descr': '<f4', 'fortran_order': False, 'shape': (1000, 3}",
        "hdr_unclosed_string.npy": "{'descr': '<f4, 'fortran_order': False, 'shape': (100, 3)}",
        "hdr_nested_dict.npy": "{'descr': {'a': '<f4'}, 'fortran_order': False, 'shape': (100, 3)}",
        "hdr_garbage_after_dict.npy": hdict() + " xyz",
        "hdr_two_dicts.npy": hdict() + hdict(),
        "hdr_missing_colon.npy": "{'descr' '<f4', 'fortran_order': False, 'shape': (100, 3)}",
        "hdr_missing_comma.npy": "{'descr': '<f4' 'fortran_order': False, 'shape': (100, 3)}",
        "hdr_nul_byte.npy": "{'descr': '<f4',\0 'fortran_order': False, 'shape': (100, 3)}",
        "hdr_unquoted_keys.npy": "{descr: '<f4', fortran_order: False, shape: (100, 3)}",
        "hdr_python_call.npy": "{'descr': '<f4', 'fortran_order': bool(0), 'shape': (100, 3)}",
        "hdr_missing_descr.npy": "{'fortran_order': False, 'shape': (100, 3)}",
        "hdr_missing_fortran.npy": "{'descr': '<f4', 'shape': (100, 3)}",
        "hdr_missing_shape.npy": "{'descr': '<f4', 'fortran_order': False}",
        "hdr_extra_key.npy": "{'descr': '<f4', 'fortran_order': False, 'shape': (100, 3), 'x': 1}",
        "hdr_key_in_string.npy": "{'note': \"'shape': (100, 3)\", 'descr': '<f4', 'fortran_order': False, 'shape': (500, 3)}",
        "hdr_descr_in_string.npy": "{'note': \"'descr': '<f4'\", 'descr': '<i4', 'fortran_order': False, 'shape': (100, 3)}",
        "hdr_fortran_in_string.npy": "{'note': \"'fortran_order': False\", 'descr': '<f4', 'fortran_order': True, 'shape': (100, 3)}",
        "hdr_dup_shape.npy": "{'descr': '<f4', 'fortran_order': False, 'shape': (500, 3), 'shape': (100, 3)}",
        "hdr_dup_descr.npy": "{'descr': '<i4', 'descr': '<f4', 'fortran_order': False, 'shape': (100, 3)}",
        "hdr_dup_fortran.npy": "{'descr': '<f4', 'fortran_order': True, 'fortran_order': False, 'shape': (100, 3)}",
        "hdr_shape_key_prefix.npy": "{'descr': '<f4', 'fortran_order': False, 'shapes': (100, 3)}",
        "hdr_descr_key_suffix.npy": "{'xdescr': '<f4', 'fortran_order': False, 'shape': (100, 3)}",
    }
    for fn, h in hdrs.items():
        p = write("npy/" + fn, npy_header(h) + F4S)
        if fn.startswith("hdr_dup_"):
            case(g, "npy-" + fn[:-4].replace("_", "-"), chk(p), [0, 2],
                 note="a duplicate key: the dict literal's last value (a valid file), or refused; never the first")
        else:
            case(g, "npy-" + fn[:-4].replace("_", "-"), chk(p), 2, [fn], ["header", "byte"],
                 note="the header is a Python dict literal with exactly descr, fortran_order, shape")
    p = write("npy/hdr_invalid_utf8.npy", npy_header(b"{'descr': '<f4', 'fortran_order': False, 'shape': (100, 3), '\xff\xfe': 1}") + F4S)
    case(g, "npy-hdr-invalid-utf8", chk(p), 2, ["hdr_invalid_utf8.npy"], ["header", "byte"])
    # descr
    for d in ["<i4", "<f2", "<c8", "|u1", "<f16", "|b1", ">i8", "<U3", "|O", "<M8[ns]",
              "<f4 ", "", "f", "<<f4", "<f3", "<f8\\x00"]:
        fn = "descr_%s.npy" % "".join(ch if ch.isalnum() else "_" for ch in d)
        p = write("npy/" + fn, npy_header(hdict("'%s'" % d, shape="(100, 3)")) + F4S)
        case(g, "npy-descr-%s" % (d.strip() or "empty").replace("|", "pipe").replace("<", "lt").replace(">", "gt").replace("[", "").replace("]", "").replace("\\", "").replace(" ", "space") , chk(p), 2, [fn],
             ["dtype", "descr"])
    for label, d in [("list", "[('x', '<f4'), ('y', '<f4'), ('z', '<f4')]"), ("int", "4"),
                     ("none", "None"), ("unquoted", "<f4")]:
        fn = "descr_%s.npy" % label
        p = write("npy/" + fn, npy_header(hdict(d, shape="(100, 3)")) + F4S)
        case(g, "npy-descr-" + label, chk(p), 2, [fn], ["dtype", "descr"])
    # fortran_order values
    for label, v in [("int1", "1"), ("string", "'True'"), ("lower", "false"), ("none", "None")]:
        fn = "fortran_%s.npy" % label
        p = write("npy/" + fn, npy_header(hdict(fortran=v, shape="(100, 3)")) + F4S)
        case(g, "npy-fortran-order-" + label, chk(p), 2, [fn, "fortran_order"])
    # shapes
    shapes = {
        "n2": ("(100, 2)", F4S), "n4": ("(75, 4)", F4S), "3": ("(3,)", F4[:36]),
        "empty_tuple": ("()", F4[:12]), "zero_rows": ("(0, 3)", b""), "3x3x1": ("(3, 3, 1)", F4[:36]),
        "1x1000x3": ("(1, 100, 3)", F4S), "3xn": ("(3, 100)", F4S), "negative": ("(-1, 3)", F4S),
        "float": ("(100.0, 3)", F4S), "string": ("('100', 3)", F4S), "no_comma": ("(100 3)", F4S),
        "list": ("[100, 3]", F4S), "int": ("100", F4S), "zero_cols": ("(100, 0)", b""),
        "hex": ("(0x64, 3)", F4S), "underscore": ("(1_00, 3)", F4S), "plus_ok": ("(+100, 3)", F4S),
        "1e18": ("(1000000000000000000, 3)", F4S), "2e64": ("(18446744073709551616, 3)", F4S),
        "huge_digits": ("(" + "9" * 40 + ", 3)", F4S), "2p62": ("(4611686018427387904, 3)", F4S),
        "max_u64_div3": ("(6148914691236517205, 3)", F4S), "n3_bool": ("(True, 3)", F4[:12]),
    }
    lenient = {"hex": [0, 2], "underscore": [0, 2], "plus_ok": [0, 2], "n3_bool": [1, 2]}
    # (N, 4) is a direction and its sampler's reported pdf a row: these rows are directions
    # cut in fours, so vectors are not unit and some "pdfs" are negative (a measured failure).
    measured = {"n4": ["reported pdf"]}
    for label, (s, data) in shapes.items():
        fn = "shape_%s.npy" % label
        p = write("npy/" + fn, npy_header(hdict(shape=s)) + data)
        if label in measured:
            case(g, "npy-shape-" + label.replace("_", "-"), chk(p), 1, measured[label])
        elif label in lenient:
            case(g, "npy-shape-" + label.replace("_", "-"), chk(p), lenient[label],
                 note="Python's literal_eval reads this as an int: read it, or refuse it by name")
        else:
            case(g, "npy-shape-" + label.replace("_", "-"), chk(p), 2, [fn], ["shape", "byte"])
    for label, s in [("1e18", "(1000000000000000000, 3)"), ("2p61", "(2305843009213693952, 3)"),
                     ("n2", "(1000, 2)")]:
        fn = "fortran_shape_%s.npy" % label
        p = write("npy/" + fn, npy_header(hdict("'<f8'", "True", s)) + F8_FORTRAN)
        case(g, "npy-fortran-shape-" + label, chk(p), 2, [fn], ["shape", "byte"],
             note="issue 10: (1e18, 3) in Fortran order says only 'Invalid argument'")
    # truncated / trailing
    tt = {
        "trunc_half_float.npy": npy()[:-2],
        "trunc_one_row.npy": npy()[:-12],
        "trunc_half.npy": small()[: 128 + 600],
        "trunc_no_data.npy": npy()[:128],
        "trunc_header_mid.npy": npy()[:60],
        "trailing_1_byte.npy": npy() + b"\0",
        "trailing_one_row.npy": npy() + F4[:12],
        "trailing_double.npy": npy(shape="(500, 3)"),
        "trailing_newline.npy": npy() + b"\n",
        "fortran_trunc.npy": npy("<f8", data=F8_FORTRAN[:-8], fortran=True),
        "fortran_trailing.npy": npy("<f8", data=F8_FORTRAN + b"\0" * 8, fortran=True),
        "fortran_trunc_col1.npy": npy("<f8", data=F8_FORTRAN[: 8 * 1500], fortran=True),
        "f8_trunc.npy": npy("<f8", data=F8[:-1]),
        "f8_trailing.npy": npy("<f8", data=F8 + F8[:24]),
    }
    for fn, data in tt.items():
        p = write("npy/" + fn, data)
        case(g, "npy-" + fn[:-4].replace("_", "-"), chk(p), 2, [fn, "byte"],
             note="the data must be exactly what the shape declares")
    # stdin / FIFO / /dev/stdin
    case(g, "npy-stdin-bad-magic", ["check", "--samples", "-", "--format", "npy", "--expect", "uniform"], 2,
         ["stdin", "byte 0"], stdin="{files}/npy/magic_zeros.npy")
    case(g, "npy-stdin-trailing", ["check", "--samples", "-", "--format", "npy", "--expect", "uniform"], 2,
         ["stdin", "byte"], stdin="{files}/npy/trailing_one_row.npy")
    case(g, "npy-stdin-fortran", ["check", "--samples", "-", "--format", "npy", "--expect", "uniform"], [0, 2],
         any_of=["fortran", "PASS"], stdin="{files}/npy/ok_f8_columns.npy")
    case(g, "npy-dev-stdin-pipe-fortran", ["check", "--samples", "/dev/stdin", "--format", "npy", "--expect", "uniform"],
         [0, 2], any_of=["fortran", "PASS"], stdin_cmd="cat '{files}/npy/ok_f8_columns.npy'",
         note="issue 10 item 2: exits 2 with only 'Illegal seek'")
    case(g, "npy-fifo-fortran", ["check", "--samples", "{tmp}/in.npy", "--expect", "uniform"], [0, 2],
         any_of=["fortran", "PASS"], fifo={"name": "in.npy", "from": "{files}/npy/ok_f8_columns.npy"},
         timeout_s=10, note="issue 10 item 2: hangs reopening the FIFO once per column")
    case(g, "npy-fifo-c-order", ["check", "--samples", "{tmp}/c.npy", "--expect", "uniform"], 0,
         fifo={"name": "c.npy", "from": "{files}/npy/ok_f4.npy"}, timeout_s=10, note="control")
    # NaN in npy: a measured failure
    nan = bytearray(F4)
    nan[12 * 10:12 * 10 + 4] = struct.pack("<f", float("nan"))
    p = write("npy/nan_row.npy", npy(data=bytes(nan)))
    case(g, "npy-nan-is-a-measured-failure", chk(p), 1, any_of=NONFINITE)
    few = write("npy/ten_rows.npy", npy(shape="(10, 3)", data=F4[:120]))
    case(g, "npy-ten-directions-inconclusive", chk(few), 1, any_of=TOO_FEW)
    one = write("npy/one_row.npy", npy(shape="(1, 3)", data=F4[:12]))
    case(g, "npy-one-direction-inconclusive", chk(one), 1, any_of=TOO_FEW)


# ---------------------------------------------------------------- check: raw
def raw_cases():
    g = "check-raw"
    p = write("raw/ok.f32", F4)
    case(g, "raw-control-f32", chk(p), 0, note="control")
    p = write("raw/ok.f64", F8)
    case(g, "raw-control-f64", chk(p), 0, note="control")
    for ext, sizes in [("f32", [1, 5, 11, 13, 23, 1000 * 12 + 4]),
                       ("f64", [1, 12, 23, 25, 47, 1000 * 24 + 8])]:
        src = F4 if ext == "f32" else F8
        for s in sizes:
            fn = "len_%d.%s" % (s, ext)
            p = write("raw/" + fn, (src * 2)[:s])
            case(g, "raw-%s-length-%d" % (ext, s), chk(p), 2, [fn, "byte"],
                 note="length not a multiple of 3 x width")
        fn = "empty." + ext
        p = write("raw/" + fn, b"")
        case(g, "raw-%s-empty" % ext, chk(p), 2, [fn], ["empty", "no directions"])
    p = write("raw/ok.bin", F4)
    case(g, "raw-unknown-extension", chk(p), 2, ["ok.bin", "format"])
    p = write("raw/noext", F4)
    case(g, "raw-no-extension", chk(p), 2, ["noext", "format"])
    case(g, "raw-f64-read-as-f32", chk("{files}/raw/ok.f64", "uniform", "--format", "f32"), 1,
         note="2000 valid-length f32 triples of garbage: a measured failure, not a crash")
    case(g, "raw-f32-read-as-f64-odd", chk("{files}/raw/len_13.f32", "uniform", "--format", "f64"), 2,
         ["len_13.f32", "byte"])
    for label, vals in [("nan", [float("nan"), 0, 1]), ("inf", [float("inf"), 0, 0]),
                        ("neg_inf", [0, float("-inf"), 0]), ("zero", [0, 0, 0]),
                        ("norm_1e300", [1e300, 0, 0]), ("norm_2", [2, 0, 0]),
                        ("subnormal", [5e-324, 0, 0])]:
        body = bytearray(F8)
        body[24 * 500:24 * 501] = struct.pack("<3d", *vals)
        fn = "bad_vector_%s.f64" % label
        p = write("raw/" + fn, bytes(body))
        frag = NONFINITE if label in ("nan", "inf", "neg_inf") else ["norm", "non-unit", "zero"]
        case(g, "raw-vector-" + label.replace("_", "-"), chk(p), 1, any_of=frag,
             note="a bad vector is a measured failure (exit 1) with its count and index")
    body = bytearray(F8)
    body[24 * 500:24 * 501] = struct.pack("<3d", 1e300, 0, 0)
    case(g, "raw-vector-norm-1e300-message", chk("{files}/raw/bad_vector_norm_1e300.f64"), 1,
         ["500"], note="issue 10: norm 1e300 was counted as 'non-finite or zero'; name index 500")
    p = write("raw/all_zero.f32", b"\0" * 12000)
    case(g, "raw-all-zero-vectors", chk(p), 1, any_of=["zero", "norm", "non-unit"])
    p = write("raw/all_nan.f32", struct.pack("<f", float("nan")) * 3000)
    case(g, "raw-all-nan", chk(p), 1, any_of=NONFINITE)
    for n in (1, 2, 10):
        fn = "few_%d.f32" % n
        p = write("raw/" + fn, F4[: 12 * n])
        case(g, "raw-%d-directions-inconclusive" % n, chk(p), 1, any_of=TOO_FEW,
             note="issue 10 item 12: must not pass on nothing")
    p = write("raw/few_10.f64", F8[:240])
    case(g, "raw-f64-10-directions-inconclusive", chk(p), 1, any_of=TOO_FEW)
    case(g, "raw-stdin-odd-length", ["check", "--samples", "-", "--format", "f32", "--expect", "uniform"], 2,
         ["stdin", "byte"], stdin="{files}/raw/len_13.f32")
    case(g, "raw-stdin-empty", ["check", "--samples", "-", "--format", "f64", "--expect", "uniform"], 2,
         [], ["empty", "no directions"], stdin="{files}/raw/empty.f64")
    case(g, "raw-dev-null", ["check", "--samples", "/dev/null", "--format", "f32", "--expect", "uniform"], 2,
         ["/dev/null"], ["empty", "no directions"])
    case(g, "raw-stdin-no-format", ["check", "--samples", "-", "--expect", "uniform"], 2, ["format"],
         stdin="{files}/raw/ok.f32")


# ---------------------------------------------------------------- check: text
def text_cases():
    g = "check-text"
    good17 = "".join("%.17g %.17g %.17g\n" % v for v in D)
    p = write("text/ok.txt", good17)
    case(g, "text-control", chk(p), 0, note="control")
    p = write("text/ok_crlf.txt", good17.replace("\n", "\r\n"))
    case(g, "text-crlf-accepted", chk(p), 0, note="CRLF line ends are text too")
    p = write("text/ok_f32_9g.txt", "".join("%.9g %.9g %.9g\n" % tuple(struct.unpack("<3f", struct.pack("<3f", *v))) for v in D))
    case(g, "text-f32-printed-9g-accepted", chk(p), 0,
         note="issue 10 item 5: exact f32 unit vectors printed with %.9g fail the f64 norm tolerance")
    p = write("text/ok_commas_tabs.csv", "".join("%.17g,%.17g,\t%.17g\n" % v for v in D))
    case(g, "text-control-commas", chk(p), 0, note="control")
    p = write("text/bom.txt", "\ufeff" + good17)
    case(g, "text-bom", chk(p), [0, 2], any_of=["BOM", "U+FEFF", "byte order mark", "PASS"],
         note="a BOM is read, or refused by name; never shown invisibly (issue 10 item 10)")
    head = "".join("%.17g %.17g %.17g\n" % v for v in D[:2])
    tail = "".join("%.17g %.17g %.17g\n" % v for v in D[3:100])
    badlines = {
        "word": "0 0 x", "two_dots": "0 0 1.0.0", "bare_e": "1e 0 0", "hex_float": "0x1p0 0 0",
        "double_minus": "--1 0 0", "semicolon": "0 0 1;", "arabic_digit": "\u0661 0 0",
        "trailing_comment": "0 0 1 # note", "two_columns": "0 1", "four_columns": "0 0 1 0",
        "one_column": "1", "five_columns": "1 0 0 0 0", "quoted": "\"0\" \"0\" \"1\"",
        "percent": "0 0 100%", "comma_decimal": "0 0 1,5 2", "brackets": "[0, 0, 1]",
        "fullwidth_digit": "\uff10 0 1", "nul": "0 0\x00 1", "only_commas": ",,,",
        "equals": "x=0 y=0 z=1", "plus_minus": "+-1 0 0", "inf_word": "infinite 0 0",
        "nan_payload": "nan(0x1) 0 0", "dot_only": ". 0 1", "exp_overflow_word": "1e99999999999999999999x 0 0",
    }
    for label, line in badlines.items():
        fn = "bad_%s.txt" % label
        p = write("text/" + fn, head + line + "\n" + tail)
        case(g, "text-" + label.replace("_", "-"), chk(p), 2, [fn, "line 3"],
             note="three numbers a line; the message names the line")
    p = write("text/invalid_utf8.txt", head.encode() + b"0 0 \xff1\n" + tail.encode())
    case(g, "text-invalid-utf8", chk(p), 2, ["invalid_utf8.txt", "line 3"])
    p = write("text/latin1.txt", head.encode() + b"0 0 1 \xe9\n" + tail.encode())
    case(g, "text-latin1-byte", chk(p), 2, ["latin1.txt", "line 3"])
    p = write("text/bad_last_line_no_newline.txt", head + tail + "0 0")
    case(g, "text-bad-last-line-no-newline", chk(p), 2, ["bad_last_line_no_newline.txt", "line 100"])
    nonfinite = {"nan": "NaN 0 1", "inf": "inf 0 0", "neg_inf": "0 -inf 0", "all_nan": "nan nan nan",
                 "overflow": "1e400 0 0", "infinity": "0 0 Infinity"}
    for label, line in nonfinite.items():
        fn = "nonfinite_%s.txt" % label
        p = write("text/" + fn, head + line + "\n" + tail)
        case(g, "text-nonfinite-" + label.replace("_", "-"), chk(p), 1, any_of=NONFINITE,
             note="a NaN is a measured failure (exit 1), not bad input")
    p = write("text/zero_vector.txt", head + "0 0 0\n" + tail)
    case(g, "text-zero-vector", chk(p), 1, any_of=["zero", "norm", "non-unit"])
    p = write("text/empty.txt", "")
    case(g, "text-empty", chk(p), 2, ["empty.txt"], ["empty", "no directions"])
    p = write("text/comments_only.txt", "# x y z\n# nothing\n\n")
    case(g, "text-comments-only", chk(p), 2, ["comments_only.txt"], ["empty", "no directions"])
    p = write("text/blank_lines_only.txt", "\n" * 5000)
    case(g, "text-blank-lines-only", chk(p), 2, ["blank_lines_only.txt"], ["empty", "no directions"])
    for n in (1, 2, 10):
        fn = "few_%d.txt" % n
        p = write("text/" + fn, "".join("%.17g %.17g %.17g\n" % v for v in D[:n]))
        case(g, "text-%d-directions-inconclusive" % n, chk(p), 1, any_of=TOO_FEW,
             note="issue 10 item 12: 1, 2 or 10 directions exit 0 today")
    p = write("text/long_line_100k.txt", "1" * 100000)
    case(g, "text-long-line-no-newline-100k", chk(p), 2, ["long_line_100k.txt", "line 1"])
    p = write("text/long_line_fields.txt", "1 " * 50000)
    case(g, "text-long-line-many-fields", chk(p), 2, ["long_line_fields.txt", "line 1"])
    cmd = ["check", "--samples", "-", "--format", "text", "--expect", "uniform"]
    case(g, "text-stdin-endless-line", cmd, 2, ["line 1"], stdin_cmd="yes 1 | tr -d '\\n'",
         timeout_s=30, note="issue 10 item 3: text with no newline is buffered whole")
    case(g, "text-stdin-endless-spaces", cmd, 2, ["line 1"], stdin_cmd="yes ' ' | tr -d '\\n'",
         timeout_s=30, note="an endless line of blanks must not be buffered whole either")
    case(g, "text-stdin-bad-line-2", cmd, 2, ["stdin", "line 2"], stdin="{files}/text/two_lines_bad.txt")
    write("text/two_lines_bad.txt", "0 0 1\n0 1\n")
    case(g, "text-npy-read-as-text", chk("{files}/npy/ok_f4.npy", "uniform", "--format", "text"), 2,
         ["ok_f4.npy", "line 1"])
    case(g, "text-read-as-npy", chk("{files}/text/ok.txt", "uniform", "--format", "npy"), 2,
         ["ok.txt", "byte 0"])


# ---------------------------------------------------------------- check: arguments
def check_arg_cases():
    g = "check-args"
    ok = "{files}/npy/ok_f4.npy"
    for t in ["cap:0", "cap:-1", "cap:1e-16", "cap:1e-15", "cap:4", "cap:nan", "cap:NaN", "cap:inf",
              "cap:-inf", "cap:", "cap:abc", "cap:0.5x", "cap:3.2", "cap:1e308", "cap:0.5:1",
              "cap: 0.5", "cap:-0", "cap:0x1", "cap:5e-324"]:
        case(g, "check-expect-" + t.replace(":", "-").replace(" ", "space"),
             chk(ok, t), 2, ["cap"], note="cap:THETA_MAX needs 1e-15 < THETA_MAX <= pi (issue 10 item 5)")
    for t, near in [("unifrom", "uniform"), ("hemisphre", "hemisphere"), ("cosin", "cosine"),
                    ("Uniform", "uniform"), ("cap", "cap"), ("capp:0.5", "cap"), (" uniform", "uniform"),
                    ("uniform ", "uniform"), ("sphere", "uniform"), ("", "uniform")]:
        case(g, "check-expect-unknown-%s%s%s" % ("sp-" if t.startswith(" ") else "", t.strip().replace(":", "-") or "empty", "-sp" if t.endswith(" ") else ""),
             chk(ok, t), 2, ["target", near])
    for a in ["0,0", "0,0,0", "1,2,3,4", "a,b,c", "nan,0,1", "inf,0,0", "", "0,0,1,", "1;0;0",
              "1 0 0", "-0,-0,-0", "1e400,0,0", "0,0,5e-324x"]:
        case(g, "check-axis-" + (a.replace(",", "_").replace(";", "semi").replace(" ", "sp").replace(".", "p") or "empty"),
             chk(ok, "hemisphere", "--axis", a), 2, ["axis"])
    case(g, "check-axis-tiny-normalizes", chk(ok, "uniform", "--axis", "1e-300,0,0"), [0, 2],
         note="a tiny axis either normalizes or is refused")
    for a in ["0", "nan", "5", "-1", "1", "inf", "-0", "1e-400", "abc", "", "0.5.1"]:
        case(g, "check-alpha-" + (a.replace(".", "p").replace("-", "neg") or "empty"),
             chk(ok, "uniform", "--alpha", a), 2, ["alpha"])
    for f, near in [("npz", "npy"), ("NPY", "npy"), ("f16", "f32"), ("", "npy"), ("raw", "f32"),
                    ("text ", "text"), ("csv", "text")]:
        case(g, "check-format-" + (f.strip() or "empty") + ("-sp" if f != f.strip() else ""),
             chk(ok, "uniform", "--format", f), 2, ["format"])
    case(g, "check-npy-read-as-f32", chk(ok, "uniform", "--format", "f32"), 2, ["ok_f4.npy", "byte"])
    for t in ["0", "-1", "abc", "1.5"]:
        case(g, "check-threads-" + t.replace("-", "neg").replace(".", "p"), chk(ok, "uniform", "--threads", t), 2,
             ["threads"])
    case(g, "check-threads-100000", chk(ok, "uniform", "--threads", "100000"), [0, 2], [],
         note="issue 10 item 4: cap the count or refuse it; never start 100000 threads")
    case(g, "check-threads-huge", chk(ok, "uniform", "--threads", "18446744073709551615"), [0, 2])
    case(g, "check-missing-file", chk("{tmp}/nope.npy"), 2, ["nope.npy"], ["no such file", "not found"])
    case(g, "check-directory", chk("{files}/npy"), 2, ["npy"], ["directory", "format"])
    case(g, "check-directory-with-format", chk("{files}/npy", "uniform", "--format", "npy"), 2, ["npy"],
         ["directory", "is a dir"])
    case(g, "check-missing-expect", ["check", "--samples", ok], 2, ["--expect"])
    case(g, "check-missing-samples", ["check", "--expect", "uniform"], 2, ["--samples"])
    case(g, "check-unknown-flag", chk(ok, "uniform", "--expected", "x"), 2, ["--expected"])
    case(g, "check-alpha-twice", chk(ok, "uniform", "--alpha", "0.01", "--alpha", "0.02"), 2, ["alpha"])
    case(g, "check-json-bad-file", chk("{files}/npy/magic_zeros.npy", "uniform", "--json"), 2,
         ["magic_zeros.npy", "byte"])
    case(g, "check-json-bad-target", chk(ok, "cap:0", "--json"), 2, ["cap"])
    case(g, "check-extra-positional", chk(ok, "uniform", "extra"), 2, ["extra"])


# ---------------------------------------------------------------- run: suites
OK_SUITE = """name = "ok"
[[check]]
kind = "jacobian"
maps = ["lat-long"]
tests = ["area:16x8"]
samples = 256
"""

UNI = """name = "s"
[[check]]
kind = "uniformity"
samplers = ["marsaglia"]
tests = ["healpix:2"]
samples = 1000
"""


def run_cases():
    g = "run-suite"
    ok = write("suites/ok.toml", OK_SUITE)
    case(g, "run-control-dry-run", ["run", ok, "--dry-run"], 0, note="control")
    case(g, "run-control-real", ["run", ok, "--out", "{tmp}/out"], 0, note="control")

    def bad(label, text, line, frags=(), any_of=(), extra=(), exit=2, note=None, binary=False):
        fn = "suites/%s.toml" % label
        p = write(fn, text if binary else text)
        base = fn.split("/")[-1]
        fr = [base] + ([("line %d" % line)] if line else []) + list(frags)
        o = {"note": note} if note else {}
        case(g, "run-" + label.replace("_", "-"), ["run", p, "--dry-run", *extra], exit, fr, any_of, **o)

    # TOML syntax
    bad("syntax_unclosed_string", 'name = "s\n[[check]]\nkind = "jacobian"\n', 1)
    bad("syntax_missing_equals", 'name = "s"\nseed 5\n', 2)
    bad("syntax_unclosed_table", 'name = "s"\n[[check\nkind = "jacobian"\n', 2)
    bad("syntax_bad_array", 'name = "s"\n[[check]]\nkind = "jacobian"\nmaps = ["lat-long",,]\n', 4)
    bad("syntax_duplicate_key", 'name = "s"\nname = "t"\n', 2, ["name"])
    bad("syntax_bad_escape", 'name = "s\\q"\n', 1)
    bad("syntax_key_with_space", 'name = "s"\nmy key = 1\n', 2)
    bad("syntax_leading_zero", 'name = "s"\nseed = 01\n', 2)
    bad("syntax_double_underscore", 'name = "s"\nseed = 1__0\n', 2)
    bad("syntax_control_char", 'name = "s\x01"\n', 1)
    bad("syntax_table_redefined", 'name = "s"\n[a]\nx = 1\n[a]\ny = 2\n', 4)
    bad("syntax_garbage", 'name = "s"\n@@@\n', 2)
    bad("syntax_unclosed_inline_table", 'name = "s"\n[[check]]\nkind = "uniformity"\nparams = { theta_max = 0.5\n', 4)
    bad("syntax_newline_in_string", 'name = "s\nt"\n', 1)
    # structure
    bad("missing_name", '[[check]]\nkind = "jacobian"\nmaps = ["lat-long"]\n', 0, ["name"])
    bad("empty_file", "", 0, ["name"])
    bad("missing_kind", 'name = "s"\n[[check]]\nmaps = ["lat-long"]\n', 2, ["kind"])
    bad("check_as_table", 'name = "s"\n[check]\nkind = "jacobian"\n', 2, ["check"])
    bad("unknown_top_key", 'name = "s"\nnmae = "t"\n', 2, ["nmae", "name"])
    bad("unknown_top_key_seeds", 'name = "s"\nseeds = 2\n', 2, ["seeds", "seed"])
    bad("unknown_check_key", UNI.replace("samples = 1000", "sampels = 1000"), 6, ["sampels", "samples"])
    bad("unknown_check_key_param", UNI + 'param = { theta_max = 0.5 }\n', 7, ["param", "params"])
    bad("unknown_params_key", UNI + 'params = { theta = 0.5 }\n', 7, ["theta", "theta_max"])
    bad("unknown_claim_key", OK_SUITE + '[[claim]]\nid = "C1"\nevidnce = ["jacobian"]\n', 9, ["evidnce", "evidence"])
    bad("unknown_check_key_expects", UNI + 'expects = "accept"\n', 7, ["expects", "expect"])
    # wrong types
    bad("type_name_int", 'name = 5\n', 1, ["name"])
    bad("type_seed_negative", 'name = "s"\nseed = -1\n', 2, ["seed"])
    bad("type_seed_string", 'name = "s"\nseed = "1"\n', 2, ["seed"])
    bad("type_seed_float", 'name = "s"\nseed = 1.5\n', 2, ["seed"])
    bad("type_seed_date", 'name = "s"\nseed = 1979-05-27\n', 2, ["seed"])
    bad("type_alpha_string", 'name = "s"\nalpha = "0.1"\n', 2, ["alpha"])
    for label, v in [("zero", "0.0"), ("one", "1.0"), ("nan", "nan"), ("negative", "-0.5"), ("inf", "inf"),
                     ("two", "2.0")]:
        bad("alpha_" + label, 'name = "s"\nalpha = %s\n' % v, 2, ["alpha"])
    bad("type_samplers_string", UNI.replace('["marsaglia"]', '"marsaglia"'), 4, ["samplers"])
    bad("type_samplers_int", UNI.replace('["marsaglia"]', '[1]'), 4, [])
    bad("type_precision_f16", UNI + 'precision = ["f16"]\n', 7, ["f16"])
    bad("type_precision_twice", UNI + 'precision = ["f32", "f32"]\n', 7, ["f32"])
    bad("type_tests_string", UNI.replace('tests = ["healpix:2"]', 'tests = "healpix:2"'), 5, ["tests"])
    bad("type_expect_bool", UNI + 'expect = true\n', 7, ["expect"])
    bad("type_params_int", UNI + 'params = 5\n', 7, ["params"])
    bad("type_kind_array", 'name = "s"\n[[check]]\nkind = ["jacobian"]\n', 3, ["kind"])
    bad("type_description_int", 'name = "s"\ndescription = 5\n', 2, ["description"])
    # params
    cone = UNI.replace('"marsaglia"', '"cone-versine"')
    for label, v in [("string", '"z"'), ("two", "[0, 0]"), ("zero", "[0, 0, 0]"), ("four", "[1, 2, 3, 4]"),
                     ("nan", "[nan, 0, 1]"), ("inf", "[inf, 0, 0]"),
                     ("strings", '["0", "0", "1"]'), ("empty", "[]")]:
        bad("axis_" + label, cone + 'params = { theta_max = 0.5, axis = %s }\n' % v, 7, ["axis"],
            note="issue 10 item 9: the planner must refuse what the run refuses")
    # Huge but finite axes are directions: normalized without overflow, accepted by the
    # planner and by the run alike.
    for label, v in [("1e200", "[1e200, 0, 0]"), ("1e300_1e300", "[1e300, 1e300, 0]")]:
        bad("axis_" + label, cone + 'params = { theta_max = 0.5, axis = %s }\n' % v, 0, [], exit=0,
            note="a finite nonzero axis, however large, is a direction")
    for label, v in [("string", '"0.5"'), ("zero", "0.0"), ("negative", "-1.0"), ("four", "4.0"),
                     ("nan", "nan"), ("inf", "inf"), ("1e-300", "1e-300"),
                     ("pi_plus", "3.1415926535897936")]:
        bad("theta_max_" + label, cone + 'params = { theta_max = %s }\n' % v, 7, ["theta_max"],
            note="theta_max in the supported range, refused at --dry-run (issue 10 item 9)")
    bad("theta_max_missing", cone, 4, ["theta_max"])
    p = write("suites/theta_max_1e-20.toml", cone + 'params = { theta_max = 1e-20 }\n')
    case(g, "run-theta-max-1e-20", ["run", p, "--dry-run"], [0, 2],
         note="supported or refused at --dry-run; tests/bad_inputs.rs cannot tell which the run does")
    bad("theta_max_on_marsaglia", UNI + 'params = { theta_max = 0.5 }\n', 7, ["theta_max"],
        note="issue 10 item 9: theta_max on a sampler that takes none")
    bad("theta_max_on_jacobian", OK_SUITE + 'params = { theta_max = 0.5 }\n', 7, ["theta_max"])
    # Lobe parameters: required by their samplers, range-checked with the key's line, refused
    # by every other sampler and by a jacobian check.
    timing = 'name = "s"\n[[check]]\nkind = "timing"\nsamplers = ["%s"]\nsamples = 1000\n'
    for sampler, key in [("vmf", "kappa"), ("hg-naive", "g"), ("ggx", "alpha"), ("phong-naive", "exponent")]:
        bad("%s_missing_%s" % (sampler.replace("-", "_"), key), timing % sampler, 4, [sampler, key],
            note="a lobe sampler needs its parameter")
    for label, key, v in [("kappa_negative", "kappa", "-1.0"), ("kappa_2e8", "kappa", "2e8"),
                          ("kappa_nan", "kappa", "nan"), ("kappa_string", "kappa", '"1e4"'),
                          ("g_one", "g", "1.0"), ("g_minus_one", "g", "-1.0"), ("g_inf", "g", "inf"),
                          ("alpha_zero", "alpha", "0.0"), ("alpha_1e3", "alpha", "1e3"),
                          ("exponent_negative", "exponent", "-0.5"), ("exponent_1e9", "exponent", "1e9")]:
        sampler = {"kappa": "vmf", "g": "hg", "alpha": "ggx", "exponent": "phong"}[key]
        bad("lobe_" + label, (timing % sampler) + 'params = { %s = %s }\n' % (key, v), 6, [key],
            note="a lobe parameter outside its range, refused at --dry-run with its line")
    bad("kappa_on_marsaglia", UNI + 'params = { kappa = 10.0 }\n', 7, ["kappa"],
        note="a lobe parameter on a sampler that takes none")
    bad("theta_max_on_vmf", (timing % "vmf") + 'params = { kappa = 10.0, theta_max = 0.5 }\n', 6,
        ["theta_max"], note="theta_max on a lobe sampler")
    bad("g_on_vmf", (timing % "vmf") + 'params = { kappa = 10.0, g = 0.5 }\n', 6, ["takes no g"])
    bad("kappa_on_jacobian", OK_SUITE + 'params = { kappa = 10.0 }\n', 7, ["kappa"])
    bad("phong_off_by_one_exponent_half", (timing % "mutant:phong-off-by-one") + 'params = { exponent = 0.5 }\n',
        6, ["exponent"], note="the mutant narrows its parameter's range")
    for sampler, key, v in [("vmf", "kappa", "1e4"), ("hg", "g", "-0.999999"), ("ggx-naive", "alpha", "1e-4"),
                            ("phong", "exponent", "1e8"), ("mutant:hg-flipped-g", "g", "0.3")]:
        bad("lobe_ok_" + sampler.replace("-", "_").replace(":", "_"),
            (timing % sampler) + 'params = { %s = %s }\n' % (key, v), 0, [], exit=0,
            note="control: a lobe sampler with its parameter in range")
    bad("lobe_mutant_default", timing % "mutant:vmf-naive-f32", 0, [], exit=0,
        note="control: a lobe mutant's parameter has a default")
    # samples
    for label, v in [("zero", "0"), ("negative", "-5"), ("fraction", "1.5"), ("2p60", "1152921504606846976"),
                     ("2p53_plus_1", "9007199254740993"), ("string", '"1e7"'), ("inf", "inf"), ("nan", "nan"),
                     ("float_2p60", "1.152921504606847e18"), ("bool", "true"), ("negative_float", "-1e6"),
                     ("i64_max", "9223372036854775807")]:
        bad("samples_" + label, UNI.replace("samples = 1000", "samples = %s" % v), 6, ["samples"])
    bad("samples_timing_2p53", 'name = "s"\n[[check]]\nkind = "timing"\nsamplers = ["marsaglia"]\nsamples = 9007199254740992\n',
        5, ["samples"], note="issue 10 item 3: --dry-run accepts what then aborts allocating 1 TiB")
    # names
    bad("unknown_kind", 'name = "s"\n[[check]]\nkind = "uniformty"\nsamplers = ["marsaglia"]\n', 3, ["uniformity"])
    bad("unknown_sampler", UNI.replace('"marsaglia"', '"marsaglai"'), 4, ["marsaglia"])
    bad("unknown_sampler_mutant", UNI.replace('"marsaglia"', '"mutant:foo"'), 4, ["mutant:foo"])
    bad("unknown_sampler_second", UNI.replace('"marsaglia"', '"marsaglia", "gausian"'), 4, ["gaussian"])
    bad("unknown_map", OK_SUITE.replace('"lat-long"', '"lat-lng"'), 4, ["lat-long"])
    bad("duplicate_map", OK_SUITE.replace('"lat-long"', '"lat-long", "lat-long"'), 4, ["lat-long"])
    bad("duplicate_sampler", UNI.replace('"marsaglia"', '"marsaglia", "marsaglia"'), 4, ["marsaglia"])
    env = 'name = "s"\n[[check]]\nkind = "envmap"\nscenes = ["constant"]\nmaps = ["lat-long"]\ntests = ["pdf"]\nsamples = 1024\nsize = "16x8"\n'
    ok_env = write("suites/ok_envmap.toml", env)
    case(g, "run-control-envmap-dry-run", ["run", ok_env, "--dry-run"], 0, note="control")
    bad("unknown_scene", env.replace('"constant"', '"sun-sky"'), 4, ["sun-and-sky"])
    for label, t, line in [("cube_0", "cube:0", 5), ("cube_huge", "cube:99999", 5), ("healpix_0", "healpix:0", 5),
                           ("latlong_0x0", "lat-long:0x0", 5), ("sobolev_9", "sobolev:9", 5),
                           ("serial_99", "serial:99", 5), ("bogus", "bogus", 5), ("rot_x", "cube:4@rot:x", 5),
                           ("cube_neg", "cube:-4", 5), ("healpix_float", "healpix:2.5", 5),
                           ("empty", "", 5), ("duplicate", "healpix:2\", \"healpix:2", 5)]:
        bad("test_" + label, UNI.replace('"healpix:2"', '"%s"' % t), line, [])
    bad("test_jacobian_area_0", OK_SUITE.replace("area:16x8", "area:0x1"), 5)
    bad("test_jacobian_huge", OK_SUITE.replace("area:16x8", "area:65536x65536"), 5)
    bad("test_precision_unknown", 'name = "s"\n[[check]]\nkind = "precision"\nmaps = ["lat-long"]\ntests = ["roundtrip"]\n', 5, ["round-trip"])
    bad("test_timing_unknown", 'name = "s"\n[[check]]\nkind = "timing"\nsamplers = ["marsaglia"]\ntests = ["batches"]\n', 5, ["batch"])
    bad("test_envmap_unknown", env.replace('["pdf"]', '["chi"]'), 6, ["chi2"])
    for label, s in [("0x0", "0x0"), ("huge", "20000x10000"), ("no_h", "256x"), ("text", "big"), ("2p27", "16384x16384")]:
        bad("envmap_size_" + label, env.replace('"16x8"', '"%s"' % s), 8, ["size"])
    bad("envmap_method_unknown", env + 'method = "alias2"\n', 9, ["alias"])
    bad("size_on_uniformity", UNI + 'size = "16x8"\n', 7, ["size"])
    bad("expect_reject_octahedral_envmap", env.replace('"lat-long"', '"equal-area-octahedral"') + 'expect = "reject"\n', 9,
        ["reject"], note="issue 10 item 9: refused only mid-run today")
    bad("expect_reject_cylindrical_envmap", env.replace('"lat-long"', '"equal-area-cylindrical"') + 'expect = "reject"\n', 9,
        ["reject"])
    bad("expect_capitalized", UNI + 'expect = "Reject"\n', 7, ["reject"])
    bad("expect_unknown", UNI + 'expect = "maybe"\n', 7, ["accept"])
    # subjects and kinds
    bad("uniformity_with_maps", UNI + 'maps = ["lat-long"]\n', 7, ["maps"])
    bad("jacobian_with_samplers", OK_SUITE + 'samplers = ["marsaglia"]\n', 7, ["samplers"])
    bad("uniformity_no_samplers", 'name = "s"\n[[check]]\nkind = "uniformity"\n', 3, ["samplers"])
    bad("envmap_no_scenes", 'name = "s"\n[[check]]\nkind = "envmap"\nmaps = ["lat-long"]\n', 3, ["scenes"])
    bad("precision_nothing", 'name = "s"\n[[check]]\nkind = "precision"\n', 3, [])
    bad("samplers_empty_list", UNI.replace('["marsaglia"]', '[]'), 3, ["samplers"])
    # ids and names
    bad("id_300_chars", UNI + 'id = "%s"\n' % ("a" * 300), 7, ["id"],
        note="issue 10 item 9: 'File name too long' after the unit ran")
    bad("name_300_chars", UNI.replace('name = "s"', 'name = "%s"' % ("n" * 300)), 1, ["name"])
    bad("id_with_slash", UNI + 'id = "a/b"\n', 7, ["id"])
    bad("id_with_space", UNI + 'id = "a b"\n', 7, ["id"])
    bad("id_leading_dash", UNI + 'id = "-a"\n', 7, ["id"])
    bad("id_empty", UNI + 'id = ""\n', 7, ["id"])
    bad("id_dotdot", UNI + 'id = ".."\n', 7, ["id"])
    bad("name_dotdot", UNI.replace('name = "s"', 'name = "../x"'), 1, ["name"])
    bad("name_empty", UNI.replace('name = "s"', 'name = ""'), 1, ["name"])
    bad("name_unicode", UNI.replace('name = "s"', 'name = "s\u00e9"'), 1, ["name"])
    two = UNI + 'id = "a"\n' + UNI.split("\n", 1)[1] + 'id = "a"\n'
    bad("duplicate_ids", two, 13, ["'a'"])
    derived = (UNI + UNI.split("\n", 1)[1] + UNI.split("\n", 1)[1] + 'id = "uniformity-1"\n')
    bad("derived_id_collision", derived, 3, ["uniformity-1"])
    bad("claim_unknown_id", OK_SUITE + '[[claim]]\nid = "C9"\nevidence = ["jacobian"]\n', 8, ["C9"])
    bad("claim_unknown_evidence", OK_SUITE + '[[claim]]\nid = "C1"\nevidence = ["jacobain"]\n', 9, ["jacobian"])
    bad("claim_twice", OK_SUITE + '[[claim]]\nid = "C1"\nevidence = ["jacobian"]\n[[claim]]\nid = "C1"\n', 11, ["C1"])
    # encodings
    p = write("suites/invalid_utf8.toml", b'name = "s"\n# comment\ndescription = "caf\xe9"\n')
    case(g, "run-invalid-utf8", ["run", p, "--dry-run"], 2, ["invalid_utf8.toml", "byte"],
         note="issue 10 item 10: a suite with invalid UTF-8 names no byte (expect byte 33)")
    p = write("suites/invalid_utf8_first_byte.toml", b'\xffname = "s"\n')
    case(g, "run-invalid-utf8-first-byte", ["run", p, "--dry-run"], 2, ["invalid_utf8_first_byte.toml", "byte 0"])
    p = write("suites/bom.toml", "\ufeff" + OK_SUITE)
    case(g, "run-bom", ["run", p, "--dry-run"], [0, 2], any_of=["BOM", "U+FEFF", "byte order mark", "suite ok"],
         note="a BOM is skipped or refused by name, never shown invisibly")
    p = write("suites/utf16.toml", OK_SUITE.encode("utf-16"))
    case(g, "run-utf16", ["run", p, "--dry-run"], 2, ["utf16.toml"])
    p = write("suites/nul_bytes.toml", b'name = "s"\n\0\0\0\n')
    case(g, "run-nul-bytes", ["run", p, "--dry-run"], 2, ["nul_bytes.toml", "line 2"])
    # empty suites: must not pass
    p = write("suites/no_checks.toml", 'name = "empty"\n')
    case(g, "run-empty-suite-dry-run", ["run", p, "--dry-run"], [1, 2], ["no_checks.toml"],
         ["no check", "empty", "nothing"], note="issue 10 item 12: a suite with no checks exits 0")
    case(g, "run-empty-suite-real", ["run", p, "--out", "{tmp}/out"], [1, 2], [],
         ["no check", "empty", "nothing"], note="issue 10 item 12")
    p = write("suites/claims_only.toml", 'name = "c"\n[[claim]]\nid = "C1"\ntext = "x"\n')
    case(g, "run-claims-only-suite", ["run", p, "--out", "{tmp}/out"], [1, 2], [],
         ["no check", "empty", "nothing", "evidence"])
    p = write("suites/comments_only.toml", '# nothing here\n\n')
    case(g, "run-comments-only", ["run", p, "--dry-run"], 2, ["comments_only.toml", "name"])

    # command-line arguments on a valid suite
    g = "run-args"
    uni = write("suites/ok_uniformity.toml", UNI.replace('name = "s"', 'name = "u"') + 'id = "correct"\n')
    for v in ["0", "-1", "nan", "inf", "1e300", "abc", "", "-0", "1e-400"]:
        case(g, "run-scale-" + (v.replace("-", "neg").replace(".", "p") or "empty"), ["run", uni, "--dry-run", "--scale", v], 2,
             ["scale"], note="--scale 1e300 saturates the budgets past the 2^53 cap (issue 10 item 3)")
    case(g, "run-scale-1e12-past-cap", ["run", uni, "--dry-run", "--scale", "1e13"], 2, ["scale"],
         note="1000 samples x 1e13 = 1e16 > 2^53")
    for v in ["0", "-1", "abc"]:
        case(g, "run-threads-" + v.replace("-", "neg"), ["run", uni, "--dry-run", "--threads", v], 2, ["threads"])
    case(g, "run-threads-100000", ["run", uni, "--dry-run", "--threads", "100000"], [0, 2], ["threads"],
         note="issue 10 item 4: capped (the plan says how many) or refused")
    case(g, "run-threads-100000-real", ["run", uni, "--threads", "100000", "--out", "{tmp}/out"], [0, 2],
         note="issue 10 item 4: must not start 100000 threads")
    for v in ["-1", "abc", "18446744073709551616", "1.5"]:
        case(g, "run-seed-" + v.replace("-", "neg").replace(".", "p"), ["run", uni, "--dry-run", "--seed", v], 2, ["seed"])
    for v, near in [("zzz", "correct"), ("correct/*/f16", "correct"), ("corect", "correct"), ("x,y", "correct")]:
        case(g, "run-only-" + v.replace("/", "_").replace("*", "star").replace(",", "_"),
             ["run", uni, "--dry-run", "--only", v], 2, [near])
    gen = ("{ echo 'name = \"big\"'; for i in $(seq 20000); do printf '[[check]]\\nkind = \"jacobian\"\\n"
           "maps = [\"lat-long\"]\\ntests = [\"area:4x2\"]\\nsamples = 16\\n'; done; }")
    case(g, "run-dry-run-20000-checks-linear", ["run", "/dev/stdin", "--dry-run"], 0, stdin_cmd=gen, timeout_s=15,
         note="issue 10 item 13: --dry-run on 20000 checks took 21.6 s (quadratic); a correct suite")
    case(g, "run-missing-suite", ["run", "{tmp}/nope.toml", "--dry-run"], 2, ["nope.toml"], ["no such file", "not found"])
    case(g, "run-suite-is-directory", ["run", "{files}/suites", "--dry-run"], 2, ["suites"])
    case(g, "run-suite-dev-null", ["run", "/dev/null", "--dry-run"], 2, ["/dev/null", "name"])
    case(g, "run-no-suite-arg", ["run", "--dry-run"], 2, ["suite"])
    case(g, "run-unknown-flag", ["run", uni, "--dryrun"], 2, ["--dryrun"])
    case(g, "run-out-is-a-file", ["run", uni, "--out", "{files}/suites/ok.toml"], 2, ["ok.toml"],
         note="the report directory is an existing file")
    case(g, "run-out-dev-full", ["run", uni, "--out", "/dev/full"], 2, ["/dev/full"])
    case(g, "run-out-unwritable-parent", ["run", uni, "--out", "/proc/hatbox-x/out"], 2, ["/proc"])


# ---------------------------------------------------------------- envmap
def hdr(w, h, header=None, body=None, res=None):
    head = header if header is not None else b"#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n"
    r = res if res is not None else b"-Y %d +X %d\n" % (h, w)
    px = body if body is not None else bytes(b for j in range(h) for i in range(w) for b in (100 + i, 100 + j, 120, 129))
    return head + r + px


def envmap_cases(hatbox):
    g = "envmap"
    okh = write("envmap/ok.hdr", hdr(16, 8))
    oke = write("envmap/ok.exr", exr_writer.exr(16, 8))
    case(g, "envmap-control-convert-hdr", ["envmap", "convert", okh, "{tmp}/o.exr", "--to", "equal-area-cylindrical"], 0,
         note="control")
    case(g, "envmap-control-preview-exr", ["envmap", "preview", oke, "{tmp}/o.png"], 0, note="control")
    if hatbox:
        out = os.path.join(FILES, "envmap", "ok_tiled.exr")
        subprocess.run([hatbox, "envmap", "convert", os.path.join(FILES, "envmap", "ok.hdr"), out, "--to", "lat-long"],
                       check=True, stdout=subprocess.DEVNULL)
    case(g, "envmap-control-tiled-exr", ["envmap", "preview", "{files}/envmap/ok_tiled.exr", "{tmp}/o.png"], 0,
         note="control")

    def both(label, fn, data, frags=(), any_of=(), note=None, exit=2):
        p = write("envmap/" + fn, data)
        o = {"note": note} if note else {}
        fr = [fn, *frags] if exit == 2 else []
        case(g, "envmap-convert-" + label, ["envmap", "convert", p, "{tmp}/o.exr", "--to", "lat-long"], exit,
             fr, any_of, **o)
        case(g, "envmap-preview-" + label, ["envmap", "preview", p, "{tmp}/o.png"], exit, fr, any_of, **o)

    both("empty-hdr", "empty.hdr", b"")
    both("empty-exr", "empty.exr", b"")
    both("text-as-hdr", "text.hdr", b"not an image at all\n")
    both("hdr-bad-magic", "bad_magic.hdr", hdr(16, 8, header=b"#?RADIANCX\nFORMAT=32-bit_rle_rgbe\n\n"))
    both("hdr-no-format", "no_format.hdr", hdr(16, 8, header=b"#?RADIANCE\n\n"), exit=[0, 2],
         note="readers commonly default a missing FORMAT to RGBE")
    both("hdr-xyze", "xyze.hdr", hdr(16, 8, header=b"#?RADIANCE\nFORMAT=32-bit_rle_xyze\n\n"))
    both("hdr-no-resolution", "no_res.hdr", hdr(16, 8, res=b""))
    both("hdr-zero-size", "zero_size.hdr", hdr(0, 0, body=b""))
    both("hdr-bad-resolution", "bad_res.hdr", hdr(16, 8, res=b"-Y abc +X 16\n"))
    both("hdr-negative-size", "neg_size.hdr", hdr(16, 8, res=b"-Y -8 +X 16\n"))
    both("hdr-huge-claimed", "huge.hdr", hdr(16, 8, res=b"-Y 100000 +X 200000\n"),
         note="issue 10 item 3: memory must follow what the file holds")
    both("hdr-16384x8192-tiny-body", "claims_16k.hdr", hdr(16, 8, res=b"-Y 8192 +X 16384\n"),
         note="issue 10 item 3: an RLE .hdr of 16384x8192 takes 7.9 GB")
    both("hdr-u32-overflow", "overflow.hdr", hdr(16, 8, res=b"-Y 4294967296 +X 16\n"))
    both("hdr-truncated", "truncated.hdr", hdr(16, 8)[:-20])
    both("hdr-rle-garbage", "rle_garbage.hdr", hdr(16, 8, body=(b"\x02\x02\x00\x10" + b"\xff" * 60) * 8))
    both("hdr-rle-wrong-width", "rle_width.hdr", hdr(16, 8, body=(b"\x02\x02\x00\x20" + b"\x80\x01" * 8) * 8))
    both("hdr-header-no-blank-line", "no_blank.hdr", b"#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n-Y 8 +X 16\n" + hdr(16, 8)[-512:])
    both("hdr-long-header", "long_header.hdr", b"#?RADIANCE\n" + b"# " + b"x" * 200000 + b"\nFORMAT=32-bit_rle_rgbe\n\n-Y 8 +X 16\n" + hdr(16, 8)[-512:],
         exit=[0, 2], note="a long comment is valid; memory stays bounded")
    p = write("envmap/aspect_3_1.hdr", hdr(24, 8))
    case(g, "envmap-convert-aspect-3-1", ["envmap", "convert", p, "{tmp}/o.exr", "--to", "lat-long"], 2,
         ["aspect_3_1.hdr"], ["2:1", "parametrization"])
    case(g, "envmap-preview-aspect-3-1", ["envmap", "preview", p, "{tmp}/o.png"], 2, ["aspect_3_1.hdr"],
         ["2:1", "parametrization"])
    # EXR headers
    base = exr_writer.exr(16, 8)
    both("exr-bad-magic", "bad_magic.exr", b"\x76\x2f\x31\x02" + base[4:])
    both("exr-version-3", "version3.exr", base[:4] + b"\x03\x00\x00\x00" + base[8:])
    both("exr-display-window-20000x10000", "display_huge.exr", exr_writer.exr(16, 8, disp=(0, 0, 19999, 9999)),
         note="issue 10 item 3: a 6.7 KB EXR whose displayWindow claims 20000x10000 grows to 7 GB")
    both("exr-data-window-huge", "data_huge.exr", exr_writer.exr(16, 8, data=(0, 0, 19999, 9999), nlines=8))
    both("exr-window-inverted", "inverted.exr", exr_writer.exr(16, 8, data=(15, 7, 0, 0), nlines=8))
    both("exr-window-overflow", "window_overflow.exr", exr_writer.exr(16, 8, data=(-2147483648, 0, 2147483647, 7), nlines=8))
    both("exr-display-negative-huge", "display_neg.exr", exr_writer.exr(16, 8, disp=(-1000000, -1000000, 1000000, 1000000)))
    both("exr-truncated-header", "trunc_header.exr", base[:60])
    hl = len(base) - 8 * 8 - 8 * (3 * 16 * 4 + 8)
    both("exr-truncated-offsets", "trunc_offsets.exr", base[:hl + 20])
    both("exr-truncated-pixels", "trunc_pixels.exr", base[:-100])
    off = len(base) - 8 * (3 * 16 * 4 + 8) - 8 * 8
    bad_off = bytearray(base)
    bad_off[off:off + 8] = struct.pack("<Q", 1 << 40)
    both("exr-offset-beyond-file", "offset_beyond.exr", bytes(bad_off))
    both("exr-compression-42", "comp42.exr", exr_writer.exr(16, 8, comp=42))
    both("exr-no-channels", "no_channels.exr", exr_writer.exr(16, 8, chans=()))
    both("exr-channel-type-7", "chan_type7.exr", exr_writer.exr(16, 8, ptype=7))
    both("exr-tiled-flag-no-tiles", "tiled_flag.exr", base[:4] + b"\x02\x02\x00\x00" + base[8:])
    both("exr-deep-flag", "deep_flag.exr", base[:4] + b"\x02\x08\x00\x00" + base[8:], exit=[0, 2])
    both("exr-attr-size-huge", "attr_huge.exr", base[:8] + b"channels\0chlist\0" + struct.pack("<i", 0x7FFFFFFF) + base[8 + 16 + 4:])
    both("exr-attr-size-negative", "attr_neg.exr", base[:8] + b"channels\0chlist\0" + struct.pack("<i", -5) + base[8 + 16 + 4:])
    both("exr-attr-name-unterminated", "attr_unterminated.exr", base[:8] + b"x" * 300)
    both("exr-only-magic", "only_magic.exr", base[:8])
    both("exr-zeros", "zeros.exr", base[:8] + b"\0" * 100)
    p = write("envmap/nan_texel.exr", exr_writer.exr(16, 8, pix=lambda x, y, c: float("nan") if (x, y, c) == (3, 2, 1) else 1.0))
    case(g, "envmap-convert-nan-texel", ["envmap", "convert", p, "{tmp}/o.exr", "--to", "lat-long"], 2,
         ["nan_texel.exr", "texel"])
    case(g, "envmap-preview-nan-texel", ["envmap", "preview", p, "{tmp}/o.png"], 2, ["nan_texel.exr", "texel"])
    p = write("envmap/neg_texel.exr", exr_writer.exr(16, 8, pix=lambda x, y, c: -1.0 if (x, y) == (0, 0) else 1.0))
    case(g, "envmap-convert-negative-texel", ["envmap", "convert", p, "{tmp}/o.exr", "--to", "lat-long"], 2,
         ["neg_texel.exr", "texel"])
    p = write("envmap/inf_texel.exr", exr_writer.exr(16, 8, pix=lambda x, y, c: float("inf") if (x, y) == (5, 5) else 1.0))
    case(g, "envmap-convert-inf-texel", ["envmap", "convert", p, "{tmp}/o.exr", "--to", "lat-long"], 2,
         ["inf_texel.exr", "texel"])
    # arguments
    for v in ["nan", "0", "inf", "-5", "-inf", "-0", "1e400", "abc", "", "-1e-300"]:
        case(g, "envmap-preview-exposure-" + (v.replace("-", "neg").replace(".", "p") or "empty"),
             ["envmap", "preview", okh, "{tmp}/o.png", "--exposure", v], 2, ["exposure"],
             note="issue 10 item 6: --exposure nan, 0, inf or -5 exits 0")
    for v, near in [("bogus", "lat-long"), ("latlong", "lat-long"), ("octahedral", "equal-area-octahedral"), ("", "lat-long")]:
        case(g, "envmap-convert-to-" + (v or "empty"), ["envmap", "convert", okh, "{tmp}/o.exr", "--to", v], 2,
             ["parametrization", near])
        case(g, "envmap-convert-from-" + (v or "empty"),
             ["envmap", "convert", okh, "{tmp}/o.exr", "--to", "lat-long", "--from", v], 2, ["parametrization", near])
    case(g, "envmap-preview-from-bogus", ["envmap", "preview", okh, "{tmp}/o.png", "--from", "cylindrical"], 2,
         ["equal-area-cylindrical"])
    case(g, "envmap-convert-missing-to", ["envmap", "convert", okh, "{tmp}/o.exr"], 2, ["--to"])
    case(g, "envmap-convert-from-octahedral-on-2-1", ["envmap", "convert", okh, "{tmp}/o.exr", "--to", "lat-long",
                                                      "--from", "equal-area-octahedral"], [0, 2],
         note="a 2:1 map read as octahedral: resampled from a non-square octahedral grid, or refused")
    for v in ["0x0", "10", "1x0", "100000x100000", "-1x2", "16x8x2", "axb", "16384x16385", "0x8"]:
        case(g, "envmap-convert-size-" + v.replace("-", "neg"), ["envmap", "convert", okh, "{tmp}/o.exr", "--to", "lat-long",
                                                                  "--size", v], 2, ["size"])
    case(g, "envmap-convert-missing-input", ["envmap", "convert", "{tmp}/nope.hdr", "{tmp}/o.exr", "--to", "lat-long"], 2,
         ["nope.hdr"], ["no such file", "not found"])
    case(g, "envmap-preview-missing-input", ["envmap", "preview", "{tmp}/nope.exr", "{tmp}/o.png"], 2,
         ["nope.exr"], ["no such file", "not found"])
    case(g, "envmap-convert-input-directory", ["envmap", "convert", "{files}/envmap", "{tmp}/o.exr", "--to", "lat-long"], 2,
         ["envmap"])
    case(g, "envmap-convert-output-jpg", ["envmap", "convert", okh, "{tmp}/o.jpg", "--to", "lat-long"], 2, ["o.jpg"],
         [".hdr", "extension"])
    case(g, "envmap-convert-output-no-extension", ["envmap", "convert", okh, "{tmp}/o", "--to", "lat-long"], 2,
         ["extension", ".hdr"])
    case(g, "envmap-convert-output-missing-dir", ["envmap", "convert", okh, "{tmp}/no/such/dir/o.exr", "--to", "lat-long"], 2,
         ["o.exr"])
    case(g, "envmap-preview-output-missing-dir", ["envmap", "preview", okh, "{tmp}/no/such/dir/o.png"], 2, ["o.png"])
    for ext in ["exr", "hdr", "png"]:
        case(g, "envmap-convert-output-full-disk-" + ext,
             ["envmap", "convert", okh, "{tmp}/full." + ext, "--to", "lat-long"], 2, ["full." + ext],
             symlinks=[["/dev/full", "full." + ext]],
             note="issue 10 item 7: on a full filesystem it prints 'wrote ...' and exits 0")
    case(g, "envmap-preview-output-full-disk", ["envmap", "preview", okh, "{tmp}/full.png"], 2, ["full.png"],
         symlinks=[["/dev/full", "full.png"]], note="issue 10 item 7")
    case(g, "envmap-unknown-subcommand", ["envmap", "convrt", okh], 2, ["convert"])
    case(g, "envmap-no-subcommand", ["envmap"], 2, ["convert"])


# ---------------------------------------------------------------- power, precision, list, top level
def other_cases():
    g = "power"
    fast = ["--only", "lat-long-naive", "--min-log2", "8", "--max-log2", "8"]
    for v in ["0", "nan", "5", "-1", "1", "inf", "abc"]:
        case(g, "power-alpha-" + v.replace("-", "neg"), ["power", "--alpha", v, *fast], 2, ["alpha"],
             note="issue 10 item 6: power --alpha 0 or nan exits 1, --alpha 5 exits 0")
    case(g, "power-min-above-max", ["power", "--min-log2", "10", "--max-log2", "5"], 2, ["log2"])
    case(g, "power-log2-40", ["power", "--only", "lat-long-naive", "--min-log2", "40", "--max-log2", "40"], 2, ["log2"])
    case(g, "power-min-negative", ["power", "--min-log2", "-1"], 2, ["min-log2"])
    case(g, "power-max-huge", ["power", "--max-log2", "4294967296"], 2, ["max-log2"])
    case(g, "power-only-unknown", ["power", "--only", "lat-long-naiv"], 2, ["lat-long-naive"])
    case(g, "power-only-empty-name", ["power", "--only", ",", "--min-log2", "8", "--max-log2", "8"], 2, ["sampler"])
    case(g, "power-only-not-a-defect", ["power", "--only", "marsaglia", "--min-log2", "8", "--max-log2", "8"], [1, 2],
         ["marsaglia"], note="no defect to measure: must not pass on nothing (issue 10 item 12)")
    case(g, "power-seed-negative", ["power", "--seed", "-1", *fast], 2, ["seed"])
    case(g, "power-unknown-flag", ["power", "--alhpa", "0.1"], 2, ["--alhpa"])
    g = "precision"
    small = ["--random-inputs", "1000"]
    case(g, "precision-cone-samples-1000-is-correct-input", ["precision", "--random-inputs", "1000", "--cone-samples", "1000"], 0,
         note="issue 10 item 5: correct samplers must pass at --cone-samples 1000", timeout_s=60)
    case(g, "precision-cone-samples-0", ["precision", *small, "--cone-samples", "0"], 2, [], ["cone-samples", "cone_samples"])
    case(g, "precision-random-inputs-0", ["precision", "--random-inputs", "0", "--cone-samples", "2000"], [0, 2],
         note="no random inputs: only the chosen ones, or refused")
    for flag in ["--random-inputs", "--cone-samples"]:
        for v in ["-1", "abc", "18446744073709551616", "1e5"]:
            case(g, "precision%s-%s" % (flag[1:], v.replace("-", "neg")), ["precision", flag, v], 2, [flag])
        case(g, "precision%s-1e18" % flag[1:], ["precision", flag, "1000000000000000000"], 2, [flag[2:]],
             note="refused before allocating, not a hang or an abort", timeout_s=20)
    case(g, "precision-seed-negative", ["precision", "--seed", "-5"], 2, ["seed"])
    case(g, "precision-unknown-flag", ["precision", "--cone", "5"], 2, ["--cone"])
    case(g, "precision-positional", ["precision", "extra"], 2, ["extra"])
    g = "list"
    case(g, "list-unknown-flag", ["list", "--jsn"], 2, ["--jsn"])
    case(g, "list-positional", ["list", "samplers"], 2, ["samplers"])
    case(g, "list-json-value", ["list", "--json=yes"], 2, ["json"])
    case(g, "list-json-twice", ["list", "--json", "--json"], 2, ["json"])
    g = "jacobian"
    case(g, "jacobian-unknown-flag", ["jacobian", "--grid", "4"], 2, ["--grid"])
    case(g, "jacobian-positional", ["jacobian", "lat-long"], 2, ["lat-long"])
    g = "top"
    case(g, "top-unknown-subcommand", ["chek"], 2, ["check"])
    case(g, "top-unknown-subcommand-far", ["zzzzzz"], 2, ["zzzzzz"])
    case(g, "top-no-subcommand", [], 2, ["usage"])
    case(g, "top-unknown-global-flag", ["--verbose", "list"], 2, ["--verbose"])
    case(g, "top-control-version", ["--version"], 0, ["hatbox"], note="control")


# ---------------------------------------------------------------- stdout full or closed
def stdout_cases():
    g = "stdout"
    ok = "{files}/npy/ok_f4.npy"
    okh = "{files}/envmap/ok.hdr"
    suite = "{files}/suites/ok.toml"
    cmds = {
        "list": ["list"],
        "list-json": ["list", "--json"],
        "check": chk(ok),
        "check-json": chk(ok, "uniform", "--json"),
        "check-fail": chk("{files}/npy/nan_row.npy"),
        "run-dry-run": ["run", suite, "--dry-run"],
        "run": ["run", suite, "--out", "{tmp}/out"],
        "envmap-convert": ["envmap", "convert", okh, "{tmp}/o.exr", "--to", "lat-long"],
        "envmap-convert-json": ["envmap", "convert", okh, "{tmp}/o.exr", "--to", "lat-long", "--json"],
        "envmap-preview": ["envmap", "preview", okh, "{tmp}/o.png"],
        "power": ["power", "--only", "lat-long-naive", "--min-log2", "8", "--max-log2", "8"],
        "help": ["--help"],
        "version": ["--version"],
        "check-help": ["check", "--help"],
    }
    verdict = {"check-fail": 1}
    for label, args in cmds.items():
        case(g, "devfull-" + label, args, 2, [], ["space", "stdout", "write"], stdout="devfull",
             note="issue 10 item 1: a full stdout is an error (exit 2), not a panic")
        case(g, "closed-pipe-" + label, args, [verdict.get(label, 0), 141], stdout="closed-pipe",
             note="issue 10 item 1: a closed pipe ends quietly, as Unix tools do (SIGPIPE or the verdict)")


import re
NEG = re.compile(r"^-(\d|\.\d|inf|0)")


def negative_value_variants():
    """clap reads '--flag -1' as two flags unless told otherwise: the space form must name the
    flag or the value; the '=' form (added as <name>-eq) must reach the command's own check."""
    extra = []
    for c in CASES:
        a = c["args"]
        for i in range(len(a) - 1):
            if a[i].startswith("--") and NEG.match(a[i + 1]):
                flag = a[i][2:]
                eq = dict(c)
                eq["name"] = c["name"] + "-eq"
                eq["args"] = a[:i] + ["%s=%s" % (a[i], a[i + 1])] + a[i + 2:]
                extra.append(eq)
                c["fragments"] = [f for f in c["fragments"] if f.lstrip("-") not in flag]
                c["any_of"] = [flag, a[i + 1][:2]]
                break
    for e in extra:
        assert e["name"] not in NAMES
        NAMES.add(e["name"])
        CASES.append(e)


def main():
    hatbox = sys.argv[1] if len(sys.argv) > 1 else None
    npy_cases()
    raw_cases()
    text_cases()
    check_arg_cases()
    run_cases()
    envmap_cases(hatbox)
    other_cases()
    stdout_cases()
    negative_value_variants()
    lines = ["# Generated by gen.py (edit that, then rerun it); run by tests/bad_inputs.rs.",
             "# exit: the allowed exit codes (141 = killed by SIGPIPE); fragments: all must appear in",
             "# stderr or stdout (case-insensitive); any_of: at least one must. {files} is this",
             "# directory's files/, {tmp} a fresh directory per case.", ""]
    for c in CASES:
        lines.append("[[case]]")
        for k, v in c.items():
            lines.append("%s = %s" % (k, toml_value(v)))
        lines.append("")
    with open(os.path.join(HERE, "cases.toml"), "w") as f:
        f.write("\n".join(lines))
    total = 0
    for root, _, fs in os.walk(FILES):
        total += sum(os.path.getsize(os.path.join(root, x)) for x in fs)
    groups = {}
    for c in CASES:
        groups[c["group"]] = groups.get(c["group"], 0) + 1
    print("%d cases, files %d bytes" % (len(CASES), total), groups)


def toml_value(v):
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, (int, float)):
        return repr(v)
    if isinstance(v, str):
        return json.dumps(v)
    if isinstance(v, list):
        return "[" + ", ".join(toml_value(x) for x in v) + "]"
    if isinstance(v, dict):
        return "{ " + ", ".join("%s = %s" % (k, toml_value(x)) for k, x in v.items()) + " }"
    raise TypeError(v)


if __name__ == "__main__":
    main()
