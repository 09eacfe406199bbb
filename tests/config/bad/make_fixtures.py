#!/usr/bin/env python3
"""Regenerates the bad-input fixtures: each is the shipped file with one defect.

Run from anywhere: python3 tests/config/bad/make_fixtures.py
test_bad_input.cpp states, per fixture, the message it must produce.
"""
import pathlib
import re

here = pathlib.Path(__file__).resolve().parent
root = here.parents[2]
urdf = (root / "config" / "lindelta.urdf").read_text()
yaml = (root / "config" / "lindelta.yaml").read_text()


def edit(text, anchor, old, new):
    """Replace the first `old` after `anchor`."""
    a = text.index(anchor)
    f = text.index(old, a)
    return text[:f] + new + text[f + len(old):]


def drop(text, start, end, anchor=None):
    """Remove from `start` (after `anchor`) up to and including `end`."""
    a = text.index(start, text.index(anchor) if anchor else 0)
    b = text.index(end, a) + len(end)
    return text[:a] + text[b:]


urdfs = {
    "malformed.urdf": edit(urdf, '<link name="slider_2">', "</link>", "</lnk>"),
    "missing_mass.urdf": drop(urdf, "    <inertial>\n", "</inertial>\n", anchor='<link name="slider_2">'),
    "missing_mass_element.urdf": edit(urdf, '<link name="link_1">', '<mass value="0.12"/>', ""),
    "negative_mass.urdf": edit(urdf, '<link name="link_3">', '<mass value="0.12"/>', '<mass value="-0.12"/>'),
    "inertia_not_pd.urdf": edit(urdf, '<link name="platform">', 'ixy="0"', 'ixy="0.01"'),
    "nan.urdf": edit(urdf, '<joint name="rail_1"', 'xyz="0.598779301015563 0 0.0400179958961678"',
                     'xyz="nan 0 0.0400179958961678"'),
    "inf.urdf": edit(urdf, '<link name="platform">', '<mass value="0.35"/>', '<mass value="inf"/>'),
    "zero_axis.urdf": edit(urdf, '<joint name="rail_2"', '<axis xyz="0.307830737662829 -0.533178477763426 -0.788010753606722"/>',
                           '<axis xyz="0 0 0"/>'),
    "missing_platform_frame.urdf": drop(urdf, '<joint name="platform_joint_3_fixed"', '<link name="platform_joint_3"/>\n'),
    "missing_tip_frame.urdf": drop(urdf, '<joint name="link_1_tip_joint"', '<link name="link_1_tip"/>\n'),
    "short_link.urdf": edit(edit(urdf, '<joint name="link_2_tip_joint"', 'xyz="0 0 -0.6"', 'xyz="0 0 -0.1"'),
                            '<link name="link_2">', 'xyz="0 0 -0.3"', 'xyz="0 0 -0.05"'),
    "link_com_off.urdf": edit(urdf, '<link name="link_1">', 'xyz="0 0 -0.3"', 'xyz="0 0 -0.31"'),
    "two_rails.urdf": edit(urdf, '<joint name="rail_3" type="prismatic">', 'rail_3', 'axis_3'),
    "rail_revolute.urdf": edit(urdf, '<joint name="rail_1"', 'type="prismatic"', 'type="revolute"'),
    "unmodelled_mass.urdf": edit(urdf, '<link name="platform_joint_2"/>', '<link name="platform_joint_2"/>',
                                 '<link name="platform_joint_2">\n    <inertial>\n      <mass value="0.05"/>\n'
                                 '      <inertia ixx="1e-5" ixy="0" ixz="0" iyy="1e-5" iyz="0" izz="1e-5"/>\n'
                                 '    </inertial>\n  </link>'),
    "dangling_joint.urdf": edit(urdf, '<joint name="rail_2"', '<child link="slider_2"/>', '<child link="slider_9"/>'),
    "no_limit.urdf": edit(urdf, '<joint name="rail_2"', '<limit lower="0.30" upper="0.90" effort="61.6" velocity="1.0"/>', ''),
    "bad_vector.urdf": edit(urdf, '<joint name="rail_3"', '<axis xyz="0.307830737662829 0.533178477763426 -0.788010753606722"/>',
                            '<axis xyz="0.307830737662829 0.533178477763426"/>'),
    "deep.urdf": "<?xml version=\"1.0\"?>\n<robot name=\"deep\">" + "<a>" * 5000 + "</a>" * 5000 + "</robot>\n",
    "joint_loop.urdf": edit(urdf, '<joint name="rail_2"', '<parent link="base"/>', '<parent link="link_2"/>'),
    "two_parents.urdf": edit(urdf, '<joint name="link_1_tip_joint"', '<child link="link_1_tip"/>', '<child link="slider_2"/>'),
    "not_urdf.urdf": "<?xml version=\"1.0\"?>\n<robt name=\"x\"/>\n",
}

shipped_urdf = "urdf: ../../../config/lindelta.urdf"
y = yaml.replace("urdf: lindelta.urdf", shipped_urdf)
yamls = {
    "good.yaml": y,  # the shipped file, from this folder: must load
    "malformed.yaml": edit(y, "controller:", "  mode: csp", "  mode: [csp"),
    "unknown_key.yaml": edit(y, "- node_id: 2", "pulley_radius:", "pulley_radious:"),
    "unknown_top_key.yaml": y.replace("\nbus:", "\nbuss:"),
    "negative_pulley.yaml": edit(y, "- node_id: 3", "pulley_radius: 0.031", "pulley_radius: -0.031"),
    "zero_counts.yaml": re.sub(r"counts_per_rev: \d+", "counts_per_rev: 0", y, count=1),
    "zero_cycle_rate.yaml": y.replace("cycle_rate: 1000", "cycle_rate: 0"),
    "nan.yaml": y.replace("payload: 0.0", "payload: .nan"),
    "inf.yaml": y.replace("sdo_timeout: 0.5", "sdo_timeout: .inf"),
    "negative_payload.yaml": y.replace("payload: 0.0", "payload: -0.1"),
    "missing_key.yaml": edit(y, "- node_id: 2", "    rated_torque: 0.64\n", ""),
    "duplicate_key.yaml": y.replace("  mode: csp", "  mode: csp\n  mode: cst"),
    "bad_mode.yaml": y.replace("mode: csp", "mode: csv"),
    "duplicate_node.yaml": y.replace("- node_id: 3", "- node_id: 1"),
    "two_axes.yaml": drop(y, "  - node_id: 3", "max_torque: 1.91\n"),
    "missing_urdf.yaml": y.replace(shipped_urdf, "urdf: no_such_robot.urdf"),
    "bad_urdf.yaml": y.replace(shipped_urdf, "urdf: zero_axis.urdf"),
    "zero_polarity.yaml": edit(y, "- node_id: 2", "polarity: 1", "polarity: 0"),
    "heartbeat.yaml": y.replace("heartbeat_timeout: 0.15", "heartbeat_timeout: 0.04"),
    "not_a_number.yaml": y.replace("approach_speed: 0.05", "approach_speed: fast"),
    "position_outside.yaml": y.replace("position: [0.30, 0.90]", "position: [0.30, 0.95]"),
    "empty.yaml": "# nothing here\n",
    "deep.yaml": "[" * 5000 + "]" * 5000 + "\n",
    "top_list.yaml": "- robot\n- axes\n",
}

for name, text in {**urdfs, **yamls}.items():
    (here / name).write_text(text)
# Latin-1, not UTF-8 (TinyXML would read past a cut-short character).
(here / "latin1.urdf").write_bytes(urdf.replace("lindelta-ref: the reference", "lindelta-ref: the r\xe9f\xe9rence", 1)
                                   .encode("latin-1"))
(here / "cut_utf8.urdf").write_bytes(urdf.encode() + b"\xd4")
print(f"wrote {len(urdfs)} URDF and {len(yamls)} YAML fixtures to {here}")
