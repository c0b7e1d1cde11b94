"""Hiwonder's servo messages without Hiwonder's packages.

Where the robot has `hiwonder_servo_msgs` (the vendor image does), its classes are used.
Elsewhere the classes are built at run time from the definitions below, as rosbag builds the
classes of a bag's unknown types; the wire format and md5sum then equal the vendor's, and no
package of the vendor's name is installed that could shadow theirs. The definitions and their
md5sums are those of the generated code of hiwonder_servo_msgs in public JetRover and ArmPi
workspaces (MultiRawIdPosDur 219f46020f0bb7e7755eb26cd4b971ed, ServoStateList
9a071e2c8f2c9207110dcfde37177dda)."""
from __future__ import annotations

from typing import Dict, Tuple

import genpy.dynamic

SEPARATOR = "=" * 80 + "\n"
COMMAND_TYPE = "hiwonder_servo_msgs/MultiRawIdPosDur"
COMMAND_DEFINITION = ("RawIdPosDur[] id_pos_dur_list\n" + SEPARATOR +
                      "MSG: hiwonder_servo_msgs/RawIdPosDur\n"
                      "uint8 id\nuint16 position\nuint16 duration\n")
STATES_TYPE = "hiwonder_servo_msgs/ServoStateList"
STATES_DEFINITION = ("ServoState[] servo_states\n" + SEPARATOR +
                     "MSG: hiwonder_servo_msgs/ServoState\n"
                     "float64 timestamp\nint32 id\nint32 goal\nint32 position\nint32 error\n"
                     "int32 voltage\n")


def vendor_or_dynamic(core_type: str, definition: str) -> Tuple[Dict[str, type], str]:
    """The classes of `core_type` and its dependencies by type name, and where they came
    from: "hiwonder_servo_msgs" (the vendor's package) or "generated"."""
    package, name = core_type.split("/")
    try:
        module = __import__(f"{package}.msg", fromlist=[name])
        classes = {f"{package}/{n}": getattr(module, n) for n in dir(module)
                   if hasattr(getattr(module, n), "_type")}
        if core_type in classes:
            return classes, package
    except ImportError:
        pass
    return genpy.dynamic.generate_dynamic(core_type, definition), "generated"


def servo_command_classes() -> Tuple[type, type, str]:
    """(MultiRawIdPosDur, RawIdPosDur, origin)."""
    classes, origin = vendor_or_dynamic(COMMAND_TYPE, COMMAND_DEFINITION)
    return classes[COMMAND_TYPE], classes["hiwonder_servo_msgs/RawIdPosDur"], origin


def servo_states_class() -> Tuple[type, str]:
    """(ServoStateList, origin)."""
    classes, origin = vendor_or_dynamic(STATES_TYPE, STATES_DEFINITION)
    return classes[STATES_TYPE], origin


def servo_state_class() -> type:
    """ServoState, one element of ServoStateList (for a driver that publishes the list)."""
    classes, _ = vendor_or_dynamic(STATES_TYPE, STATES_DEFINITION)
    return classes["hiwonder_servo_msgs/ServoState"]
