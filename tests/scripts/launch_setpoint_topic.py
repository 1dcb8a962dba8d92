#!/usr/bin/env python3
"""Every controller a launch file starts subscribes its set-point on the documented name,
<namespace>/controller/setpoint (docs/lab_model.md "Set-point topic").

Usage: launch_setpoint_topic.py FILE [name:=value ...]. Prints what it checked; exit 0 when
every controller (node controller_node or nodelet ControllerNodelet) remaps `setpoint` to
`controller/setpoint` in its namespace, or the file starts none; 1 otherwise."""
import sys

import roslaunch.config
import roslaunch.xmlloader


def main():
    path, argv = sys.argv[1], sys.argv[2:]
    config = roslaunch.config.ROSLaunchConfig()
    loader = roslaunch.xmlloader.XmlLoader()
    loader.ignore_unset_args = False  # as roslaunch.config.load_config_default sets it
    loader.load(path, config, argv=argv, verbose=False)
    controllers = [n for n in config.nodes
                   if n.type == "controller_node" or "ControllerNodelet" in (n.args or "")]
    failures = 0
    for node in controllers:
        ns = node.namespace if node.namespace.endswith("/") else node.namespace + "/"
        documented = ns + "controller/setpoint"
        to = dict(node.remap_args).get("setpoint")
        resolved = to if to is None or to.startswith("/") else ns + to
        if resolved == documented:
            print("%s%s: setpoint -> %s" % (ns, node.name, documented))
        else:
            failures += 1
            print("%s%s subscribes its set-point on %s, not on the documented %s "
                  "(add <remap from=\"setpoint\" to=\"controller/setpoint\"/>)"
                  % (ns, node.name, resolved or ns + "setpoint", documented))
    if not controllers:
        print("no controller in %s" % path)
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
