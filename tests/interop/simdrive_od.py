"""The object dictionary of lindelta's simulated CiA 402 drive as a master
reads it from the drive's description (what an EDS would say): the objects,
their types, access and PDO mappability, for python-canopen. Written from
CiA 301 / CiA 402 and the drive's documented objects, not generated from its
code, so that a drive that disagrees shows up as a failed check."""
from canopen.objectdictionary import ODArray, ODRecord, ODVariable, ObjectDictionary
from canopen.objectdictionary import datatypes as t

U8, U16, U32, I8, I16, I32 = t.UNSIGNED8, t.UNSIGNED16, t.UNSIGNED32, t.INTEGER8, t.INTEGER16, t.INTEGER32
STR, DOM = t.VISIBLE_STRING, t.DOMAIN


def _var(name, index, sub, dtype, access, mappable=False):
    v = ODVariable(name, index, sub)
    v.data_type, v.access_type, v.pdo_mappable = dtype, access, mappable
    return v


def _compound(kind, name, index, members):
    c = kind(name, index)
    for sub, (mname, dtype, access) in enumerate(members) if isinstance(members, list) else members.items():
        c.add_member(_var(mname, index, sub, dtype, access))
    return c


def drive_od():
    od = ObjectDictionary()
    simple = [
        (0x1000, "Device type", U32, "const", False),
        (0x1001, "Error register", U8, "ro", False),
        (0x1005, "COB-ID SYNC", U32, "rw", False),
        (0x1006, "Communication cycle period", U32, "rw", False),
        (0x1008, "Manufacturer device name", STR, "const", False),
        (0x1014, "COB-ID EMCY", U32, "rw", False),
        (0x1017, "Producer heartbeat time", U16, "rw", False),
        (0x2000, "User data", DOM, "rw", False),
        (0x6007, "Abort connection option code", I16, "rw", False),
        (0x603F, "Error code", U16, "ro", True),
        (0x6040, "Controlword", U16, "rw", True),
        (0x6041, "Statusword", U16, "ro", True),
        (0x605A, "Quick stop option code", I16, "rw", False),
        (0x605D, "Halt option code", I16, "rw", False),
        (0x605E, "Fault reaction option code", I16, "rw", False),
        (0x6060, "Modes of operation", I8, "rw", True),
        (0x6061, "Modes of operation display", I8, "ro", True),
        (0x6064, "Position actual value", I32, "ro", True),
        (0x6065, "Following error window", U32, "rw", False),
        (0x6066, "Following error time out", U16, "rw", False),
        (0x606C, "Velocity actual value", I32, "ro", True),
        (0x6071, "Target torque", I16, "rw", True),
        (0x6072, "Max torque", U16, "rw", True),
        (0x6076, "Motor rated torque", U32, "rw", False),  # rw, as CiA 402 declares it
        (0x6077, "Torque actual value", I16, "ro", True),
        (0x607A, "Target position", I32, "rw", True),
        (0x607C, "Home offset", I32, "rw", True),
        (0x6084, "Profile deceleration", U32, "rw", True),
        (0x6085, "Quick stop deceleration", U32, "rw", True),
        (0x6098, "Homing method", I8, "rw", True),
        (0x609A, "Homing acceleration", U32, "rw", True),
        (0x60B2, "Torque offset", I16, "rw", True),
        (0x6502, "Supported drive modes", U32, "ro", False),
    ]
    for index, name, dtype, access, mappable in simple:
        od.add_object(_var(name, index, 0, dtype, access, mappable))
    od.add_object(_compound(ODArray, "Pre-defined error field", 0x1003,
                            [("Number of errors", U8, "rw")] + [(f"Standard error field {k}", U32, "ro") for k in range(1, 9)]))
    od.add_object(_compound(ODArray, "Consumer heartbeat time", 0x1016,
                            [("Number of entries", U8, "const"), ("Consumer heartbeat time 1", U32, "rw")]))
    od.add_object(_compound(ODRecord, "Identity object", 0x1018,
                            [("Number of entries", U8, "const"), ("Vendor-ID", U32, "const"), ("Product code", U32, "const"),
                             ("Revision number", U32, "const"), ("Serial number", U32, "const")]))
    od.add_object(_compound(ODArray, "Error behaviour", 0x1029,
                            [("Number of entries", U8, "const"), ("Communication error", U8, "rw")]))
    od.add_object(_compound(ODArray, "Homing speeds", 0x6099,
                            [("Number of entries", U8, "const"), ("Speed during search for switch", U32, "rw"),
                             ("Speed during search for zero", U32, "rw")]))
    od.add_object(_compound(ODRecord, "Interpolation time period", 0x60C2,
                            [("Number of entries", U8, "const"), ("Interpolation time period value", U8, "rw"),
                             ("Interpolation time index", I8, "rw")]))
    for k in range(4):
        od.add_object(_compound(ODRecord, f"RPDO {k + 1} communication parameter", 0x1400 + k,
                                [("Highest sub-index supported", U8, "const"), ("COB-ID used by RPDO", U32, "rw"),
                                 ("Transmission type", U8, "rw")]))
        od.add_object(_compound(ODRecord, f"TPDO {k + 1} communication parameter", 0x1800 + k,
                                {0: ("Highest sub-index supported", U8, "const"), 1: ("COB-ID used by TPDO", U32, "rw"),
                                 2: ("Transmission type", U8, "rw"), 3: ("Inhibit time", U16, "rw"),
                                 5: ("Event timer", U16, "rw")}))
        for base, what in ((0x1600, "RPDO"), (0x1A00, "TPDO")):
            od.add_object(_compound(ODRecord, f"{what} {k + 1} mapping parameter", base + k,
                                    [("Number of mapped objects", U8, "rw")] +
                                    [(f"Mapped object {s}", U32, "rw") for s in range(1, 9)]))
    return od
