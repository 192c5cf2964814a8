#!/usr/bin/env python3
"""bench/foxglove/hilbench_layout.json against the channels the bench
serves (`hilbench channels --format json`): every plotted path names an
advertised topic and a field its JSON Schema has (an array index only on an
array field), every panel of the layout tree has a config, and the plots a
person wants first are there (attitude against its reference per axis,
motors, rotor speeds, lateness). A planted bad path must be caught.

    layout_check.py HILBENCH LAYOUT
"""
import json
import re
import subprocess
import sys


def problems(layout, channels):
    schema = {c["topic"]: c["schema"]["properties"] for c in channels}
    out = []
    panels = set()

    def walk(node):
        if isinstance(node, str):
            panels.add(node)
        else:
            walk(node["first"])
            walk(node["second"])

    walk(layout["layout"])
    for p in sorted(panels - set(layout["configById"])):
        out.append(f"panel {p} in the layout has no config")
    paths = []
    for pid, cfg in layout["configById"].items():
        for p in cfg.get("paths", []):
            paths.append(p["value"])
        if "topicPath" in cfg:
            paths.append(cfg["topicPath"])
    for path in paths:
        m = re.fullmatch(r"(/[a-z_]+)(?:\.([a-z_A-Z0-9]+)(\[\d+\])?)?", path)
        if not m or m.group(1) not in schema:
            out.append(f"{path}: no such topic")
            continue
        field, index = m.group(2), m.group(3)
        if field is None:
            continue
        props = schema[m.group(1)]
        if field not in props:
            out.append(f"{path}: {m.group(1)} has no field {field}")
        elif (index is not None) != (props[field].get("type") == "array"):
            out.append(f"{path}: an index on a field that is not an array, or none on one that is")
    for want in ["/attitude.roll_deg", "/attitude.roll_ref_deg", "/attitude.pitch_deg", "/attitude.pitch_ref_deg",
                 "/attitude.yaw_rate_dps", "/attitude.yaw_rate_ref_dps", "/motors.esc[0]", "/rotors.speed_radps[0]",
                 "/timing.lateness_us"]:
        if want not in paths:
            out.append(f"the layout does not plot {want}")
    return out


def main(exe, layout_path):
    channels = json.loads(subprocess.run([exe, "channels", "--format", "json"], check=True, capture_output=True,
                                         text=True).stdout)
    layout = json.load(open(layout_path))
    bad = problems(layout, channels)
    if bad:
        print("FAIL " + "\nFAIL ".join(bad))
        return 1
    n = sum(len(c.get("paths", [])) for c in layout["configById"].values())
    print(f"ok   {layout_path}: {len(layout['configById'])} panels, {n} plotted paths, each an advertised field")
    planted = json.loads(json.dumps(layout))
    planted["configById"]["Plot!roll"]["paths"][0]["value"] = "/attitude.rol_deg"
    if not problems(planted, channels):
        print("FAIL a planted path /attitude.rol_deg passed the check")
        return 1
    print("ok   planted /attitude.rol_deg: caught")
    return 0


if __name__ == "__main__":
    sys.exit(main(*sys.argv[1:3]))
