#!/usr/bin/env python3
"""Writes evoloco/wire_checks.hpp from the .lcm files: one bounds-checking walk per type.

lcm-gen's C++ decoders resize vectors and strings from the untrusted length fields before they
compare those lengths with the bytes they have, and compute byte counts in int. The walks this
script writes read the same layout without allocating anything, and check every length field:
non-negative, at most its declared maximum, and within the bytes that are left. Only a message
whose walk succeeds is handed to lcm-gen's decode (core/transport/message_codec.h).

A length field's maximum comes from its comment in the .lcm file: `// ... [max N]`. A length
field without one is bounded by the bytes left only. A string's maximum is kMaxStringBytes
unless its own comment says `[max N]`.

  gen_wire_checks.py OUT.hpp FILE.lcm ...
"""
import re
import sys

PRIMITIVE_SIZE = {
    "int8_t": 1, "byte": 1, "boolean": 1, "int16_t": 2, "int32_t": 4, "int64_t": 8,
    "float": 4, "double": 8,
}
INTEGER_READ = {"int8_t": "i8", "int16_t": "i16", "int32_t": "i32", "int64_t": "i64"}

FIELD = re.compile(r"^\s*([A-Za-z_][\w.]*)\s+([A-Za-z_]\w*)\s*((?:\[[^\]]+\]\s*)*);\s*(//.*)?$")
CONST = re.compile(r"^\s*const\s")
STRUCT = re.compile(r"^\s*struct\s+(\w+)")
PACKAGE = re.compile(r"^\s*package\s+(\w+)\s*;")
MAX = re.compile(r"\[max\s+(\d+)\]")


class LcmError(Exception):
    pass


def parse(path):
    """Returns (package, struct name, [(type, name, [dims], max or None)])."""
    package, name, fields = None, None, []
    in_body = False
    for lineno, raw in enumerate(open(path, encoding="utf-8"), 1):
        line = raw.rstrip("\n")
        code = line.split("//", 1)[0].strip()
        if not code:
            continue
        if m := PACKAGE.match(code):
            package = m.group(1)
            continue
        if m := STRUCT.match(code):
            name = m.group(1)
            continue
        if code == "{":
            in_body = True
            continue
        if code == "}":
            in_body = False
            continue
        if not in_body or CONST.match(code):
            continue
        m = FIELD.match(line)
        if not m:
            raise LcmError(f"{path}:{lineno}: cannot read field '{line.strip()}'")
        ftype, fname, dims_text, comment = m.groups()
        dims = [d.strip() for d in re.findall(r"\[([^\]]+)\]", dims_text or "")]
        mx = MAX.search(comment or "")
        fields.append((ftype.split(".")[-1], fname, dims, int(mx.group(1)) if mx else None))
    if not package or not name:
        raise LcmError(f"{path}: no package or struct")
    return package, name, fields


def emit_type(package, name, fields, known):
    out = []
    out.append(f"template <>\nstruct WireCheck<::{package}::{name}> {{")
    out.append(f'  static constexpr const char* kName = "{name}";')
    out.append("  static DecodeStatus walk(WireReader& r) {")
    ints = {}
    maxima = {}
    sizing = {d for _, _, dims, _ in fields for d in dims if not d.isdigit()}
    for ftype, fname, dims, mx in fields:
        if mx is not None:
            maxima[fname] = mx
    for ftype, fname, dims, _ in fields:
        count_terms = []
        for d in dims:
            if d.isdigit():
                count_terms.append(d)
            elif d in ints:
                count_terms.append(f"v_{d}")
            else:
                raise LcmError(f"{name}.{fname}: dimension '{d}' is not an earlier integer field")
        count = " * ".join(f"uint64_t{{{t}}}" if t.isdigit() else f"static_cast<uint64_t>({t})"
                           for t in count_terms) or "uint64_t{1}"
        if ftype in PRIMITIVE_SIZE:
            if not dims and fname in sizing:
                if ftype not in INTEGER_READ:
                    raise LcmError(f"{name}.{fname}: a dimension must be an integer field")
                # It sizes a later array: read it and check it now.
                ints[fname] = ftype
                out.append(f"    int64_t v_{fname} = 0;")
                out.append(f"    if (!r.{INTEGER_READ[ftype]}(v_{fname})) "
                           f"return r.too_long(\"{name}.{fname}\");")
                if fname in maxima:
                    out.append(f"    if (v_{fname} < 0 || v_{fname} > {maxima[fname]}) "
                               f"return r.bad_length(\"{name}.{fname}\", v_{fname});")
                continue
            for t in count_terms:
                if not t.isdigit() and t[2:] not in maxima:
                    out.append(f"    if ({t} < 0) return r.bad_length(\"{name}.{fname}\", {t});")
            out.append(f"    if (!r.skip({PRIMITIVE_SIZE[ftype]}, {count})) "
                       f"return r.too_long(\"{name}.{fname}\");")
        elif ftype == "string":
            smax = "kMaxStringBytes"
            for t in count_terms:
                if not t.isdigit() and t[2:] not in maxima:
                    out.append(f"    if ({t} < 0) return r.bad_length(\"{name}.{fname}\", {t});")
            # Each string takes at least 5 bytes, so the count is checked before the loop.
            out.append(f"    if (!r.fits(5, {count})) return r.too_long(\"{name}.{fname}\");")
            out.append(f"    for (uint64_t i = 0, n = {count}; i < n; ++i) {{")
            out.append(f"      if (const DecodeStatus s = r.string(\"{name}.{fname}\", {smax}); "
                       "s != DecodeStatus::kOk) return s;")
            out.append("    }")
        elif ftype in known:
            for t in count_terms:
                if not t.isdigit() and t[2:] not in maxima:
                    out.append(f"    if ({t} < 0) return r.bad_length(\"{name}.{fname}\", {t});")
            out.append(f"    if (!r.fits(WireCheck<::{package}::{ftype}>::kMinBytes, {count})) "
                       f"return r.too_long(\"{name}.{fname}\");")
            out.append(f"    for (uint64_t i = 0, n = {count}; i < n; ++i) {{")
            out.append(f"      if (const DecodeStatus s = WireCheck<::{package}::{ftype}>::walk(r); "
                       "s != DecodeStatus::kOk) return s;")
            out.append("    }")
        else:
            raise LcmError(f"{name}.{fname}: unknown type '{ftype}'")
    out.append("    return DecodeStatus::kOk;")
    out.append("  }")
    out.append("  // Fewest bytes one value of this type takes on the wire (all arrays empty).")
    out.append(f"  static constexpr uint64_t kMinBytes = {min_bytes(fields, known)};")
    out.append("};")
    return "\n".join(out)


def min_bytes(fields, known):
    total = 0
    for ftype, _, dims, _ in fields:
        if any(not d.isdigit() for d in dims):
            continue
        n = 1
        for d in dims:
            n *= int(d)
        if ftype in PRIMITIVE_SIZE:
            total += PRIMITIVE_SIZE[ftype] * n
        elif ftype == "string":
            total += 5 * n
        else:
            total += known[ftype] * n
    return total


def main():
    if len(sys.argv) < 3:
        sys.exit(__doc__)
    out_path, files = sys.argv[1], sys.argv[2:]
    types = [parse(f) for f in files]
    by_name = {name: (package, name, fields) for package, name, fields in types}
    # Nested types first, so each walk can name the walks it calls.
    ordered, done = [], set()

    def visit(n, stack=()):
        if n in done:
            return
        if n in stack:
            raise LcmError(f"recursive type {n}")
        for ftype, _, _, _ in by_name[n][2]:
            if ftype in by_name:
                visit(ftype, stack + (n,))
        done.add(n)
        ordered.append(by_name[n])

    for n in sorted(by_name):
        visit(n)
    known = {}
    parts = [
        "// Generated by lcmtypes/gen_wire_checks.py from the .lcm files. Do not edit.",
        "#pragma once",
        "#include <cstdint>",
        "",
        '#include "lcmtypes/wire_reader.h"',
    ]
    parts += [f'#include "{p}/{n}.hpp"' for p, n, _ in ordered]
    parts += ["", "namespace evoloco::wire {", ""]
    for package, name, fields in ordered:
        parts.append(emit_type(package, name, fields, known))
        parts.append("")
        known[name] = min_bytes(fields, known)
    parts.append("}  // namespace evoloco::wire")
    with open(out_path, "w", encoding="utf-8") as f:
        f.write("\n".join(parts) + "\n")


if __name__ == "__main__":
    try:
        main()
    except LcmError as e:
        sys.exit(f"gen_wire_checks.py: {e}")
