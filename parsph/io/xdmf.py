"""XDMF 3 sidecar: every snapshot as one grid of a temporal collection (Polyvertex
topology, one attribute per field), so that ParaView and VisIt open the run in one step."""

from xml.sax.saxutils import quoteattr

FIELDS = (("velocity", "Vector", 3, "Float", 8), ("density", "Scalar", 1, "Float", 8),
          ("pressure", "Scalar", 1, "Float", 8), ("mass", "Scalar", 1, "Float", 8),
          ("nu_t", "Scalar", 1, "Float", 8), ("id", "Scalar", 1, "Int", 8),
          ("kind", "Scalar", 1, "UInt", 1))


def _item(href, n, width, number, precision):
    dims = f"{n} {width}" if width > 1 else f"{n}"
    return (f'<DataItem Dimensions="{dims}" NumberType="{number}" Precision="{precision}" '
            f'Format="HDF">{href}</DataItem>')


def write(path, snapshots, fields=None):
    """snapshots: list of (time, relative file name, particle count); fields: the attribute
    names the snapshots hold (None: all)."""
    lines = ['<?xml version="1.0" ?>', '<Xdmf Version="3.0">', "<Domain>",
             '<Grid Name="particles" GridType="Collection" CollectionType="Temporal">']
    for time, rel, n in snapshots:
        lines.append(f'<Grid Name={quoteattr(rel)} GridType="Uniform">')
        lines.append(f'<Time Value="{float(time)!r}"/>')
        lines.append(f'<Topology TopologyType="Polyvertex" NumberOfElements="{n}"/>')
        lines.append('<Geometry GeometryType="XYZ">'
                     + _item(f"{rel}:/particles/position", n, 3, "Float", 8) + "</Geometry>")
        for name, kind, width, number, precision in FIELDS:
            if fields is not None and name not in fields and name != "id":
                continue
            lines.append(f'<Attribute Name="{name}" AttributeType="{kind}" Center="Node">'
                         + _item(f"{rel}:/particles/{name}", n, width, number, precision)
                         + "</Attribute>")
        lines.append("</Grid>")
    lines += ["</Grid>", "</Domain>", "</Xdmf>"]
    with open(path, "w") as f:
        f.write("\n".join(lines) + "\n")
