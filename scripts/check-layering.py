#!/usr/bin/env python3
"""Checks that the components' includes follow their declared dependencies.

Each folder of lib/ is one component; the target_link_libraries of its
CMakeLists.txt declare which components it depends on. This script fails
when:
  - the declared graph breaks the layering: a component depends on one that
    is not below it (LAYERS) or sits beside it (BESIDE), or the graph has a
    cycle;
  - a file of a component includes a header of a component it does not
    depend on (directly or through the ones it declares);
  - a declared dependency is not used by any include (declared exactly).
The public headers (include/shaderjit) belong to the component that
implements them (OWNERS) and count as that component's files.

Usage: check-layering.py [SOURCE_DIR]
"""
import pathlib
import re
import sys

# Lower components first; Render sits beside the compiler stack, below the
# Runtime whose public interface takes its pixel spans.
LAYERS = {
    "Support": 0,
    "Frontend": 1, "Render": 1,
    "Analysis": 2,
    "Transforms": 3,
    "JIT": 4,
    "Runtime": 5,
    "Session": 6,
}
# Neither side of each pair may depend on the other.
BESIDE = [("Render", c) for c in ("Frontend", "Analysis", "Transforms", "JIT")]
OWNERS = {
    "Diagnostic.h": "Support", "InputFile.h": "Support", "Timing.h": "Support",
    "Plane.h": "Support",
    "GBuffer.h": "Render", "Image.h": "Render", "Scene.h": "Render",
    "Shader.h": "Frontend",
    "Engine.h": "Runtime", "Check.h": "Runtime", "Texture.h": "Runtime",
    "Session.h": "Session", "Version.h": "Session",
}

INCLUDE = re.compile(r'^\s*#\s*include\s+"([^"]+)"', re.M)
LINK = re.compile(r"target_link_libraries\(\s*shaderjit(\w+)([^)]*)\)", re.S)


def main():
    root = pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else ".").resolve()
    errors = []
    components = sorted(p.name for p in (root / "lib").iterdir()
                        if (p / "CMakeLists.txt").is_file())
    for c in components:
        if c not in LAYERS:
            errors.append(f"lib/{c}: a component with no layer in LAYERS")
    headers = sorted(p.name for p in (root / "include/shaderjit").glob("*.h"))
    for h in headers:
        if h not in OWNERS:
            errors.append(f"include/shaderjit/{h}: no owning component in OWNERS")

    deps = {c: set() for c in components}
    for c in components:
        text = (root / "lib" / c / "CMakeLists.txt").read_text()
        for name, rest in LINK.findall(text):
            if name != c:
                continue
            for d in re.findall(r"\bshaderjit([A-Z]\w*)\b", rest):
                if d in deps:
                    deps[c].add(d)
        for d in sorted(deps[c]):
            if LAYERS.get(d, 99) >= LAYERS.get(c, -1):
                errors.append(f"lib/{c}/CMakeLists.txt: depends on {d}, "
                              f"which is not below it")
            if (c, d) in BESIDE or (d, c) in BESIDE:
                errors.append(f"lib/{c}/CMakeLists.txt: depends on {d}, "
                              f"which sits beside it")

    def closure(c, seen=()):
        out = set()
        for d in deps[c]:
            if d in seen:
                errors.append(f"dependency cycle through {c} and {d}")
                continue
            out |= {d} | closure(d, seen + (c,))
        return out

    def owner(include):
        first, _, rest = include.partition("/")
        if first == "shaderjit":
            return OWNERS.get(rest)
        return first if first in deps and rest else None

    used = {c: set() for c in components}
    for c in components:
        allowed = closure(c) | {c}
        files = [p for p in (root / "lib" / c).rglob("*")
                 if p.suffix in (".h", ".cpp") and "Dialect" not in p.parts]
        files += [root / "include/shaderjit" / h for h in headers
                  if OWNERS.get(h) == c]
        for f in sorted(files):
            for inc in INCLUDE.findall(f.read_text()):
                o = owner(inc)
                if o is None or o == c:
                    continue
                used[c].add(o)
                if o not in allowed:
                    errors.append(f"{f.relative_to(root)}: includes {inc} "
                                  f"({o}), but {c} does not depend on {o}")
    for c in components:
        for d in sorted(deps[c] - used[c]):
            errors.append(f"lib/{c}/CMakeLists.txt: declares {d}, "
                          f"but no file of {c} includes its headers")

    for e in errors:
        print(f"layering: {e}", file=sys.stderr)
    if not errors:
        print("layering: " + "; ".join(
            f"{c} -> {', '.join(sorted(deps[c])) or '(nothing)'}"
            for c in sorted(components, key=lambda c: (LAYERS.get(c, 99), c))))
    return 1 if errors else 0


if __name__ == "__main__":
    sys.exit(main())
