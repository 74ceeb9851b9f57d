"""Writes docs/filters/NAME.md, a page per proxy of ParaViewPlugin.xml
(reader, writer, filters) with every property: type, default, domain,
whether the GUI shows it by default, and its documentation; and
docs/FILTERS.md, their index. Run:
    python3 docs/make_filter_pages.py [OUTDIR]
(OUTDIR defaults to docs/). The test Docs.filter_pages checks that the
committed pages are current.
"""
import os
import re
import sys
import xml.etree.ElementTree as ET

HERE = os.path.dirname(os.path.abspath(__file__))
XML = os.path.join(HERE, "..", "ParaViewPlugin.xml")
PROPERTY_TAGS = {"IntVectorProperty": "int", "DoubleVectorProperty": "double", "IdTypeVectorProperty": "id",
                 "StringVectorProperty": "string", "InputProperty": "input"}


def text(element):
    doc = element.find("Documentation") if element is not None else None
    return re.sub(r"\s+", " ", (doc.text or "")).strip() if doc is not None else ""


def domain(prop):
    for d in prop:
        if d.tag == "EnumerationDomain":
            return ", ".join("%s = %s" % (e.get("value"), e.get("text")) for e in d.findall("Entry"))
        if d.tag == "BooleanDomain":
            return "0 or 1"
        if d.tag in ("IntRangeDomain", "DoubleRangeDomain"):
            return "%s .. %s" % (d.get("min", "-inf"), d.get("max", "inf"))
        if d.tag == "DataTypeDomain":
            return ", ".join(t.get("value") for t in d.findall("DataType"))
        if d.tag == "FileListDomain":
            return "a file name"
    return ""


def default(prop, kind):
    value = prop.get("default_values")
    if value is None:
        return ""
    if kind == "int":
        for d in prop.findall("EnumerationDomain"):
            for e in d.findall("Entry"):
                if e.get("value") == value:
                    return "%s (%s)" % (value, e.get("text"))
    return value


def rows(proxy, settings):
    out = []
    for prop in proxy:
        if prop.tag in PROPERTY_TAGS:
            out.append((prop, PROPERTY_TAGS[prop.tag]))
        elif prop.tag == "SubProxy":
            exposed = [p.get("name") for p in prop.iter("Property")]
            by_name = {p.get("name"): p for p in settings if p.tag in PROPERTY_TAGS}
            out.extend((by_name[name], PROPERTY_TAGS[by_name[name].tag]) for name in exposed)
    return out


NOTE = ["Generated from `ParaViewPlugin.xml` by `python3 docs/make_filter_pages.py`; do not edit.", ""]


def proxy_page(group, proxy, settings):
    label = proxy.get("label") or proxy.get("name")
    doc = proxy.find("Documentation")
    short = doc.get("short_help", "") if doc is not None else ""
    where = {"sources": "File > Open", "writers": "File > Save Data", "filters": "Filters > AnimGC"}[group]
    call = "SaveData('out.agc', proxy=source, ...)" if group == "writers" else proxy.get("name") + "(...)"
    lines = ["# %s" % label, ""] + NOTE + [
        "`%s` (VTK class `%s`), %s; in pvpython `%s`." % (proxy.get("name"), proxy.get("class"), where, call), ""]
    if short:
        lines += ["**%s**" % short, ""]
    if text(proxy):
        lines += [text(proxy), ""]
    lines += ["\"GUI\" says where ParaView's properties panel shows a property: *default* (always), *advanced*",
              "(after the gear button), *info* (read-only information), *hidden*.", "",
              "| property | type | default | domain | GUI | what it does |", "|---|---|---|---|---|---|"]
    for prop, kind in rows(proxy, settings):
        if prop.get("information_only") == "1":
            shown = "info"
        else:
            shown = {"advanced": "advanced", "never": "hidden"}.get(prop.get("panel_visibility"), "default")
        cells = [prop.get("name"), kind, default(prop, kind), domain(prop), shown, text(prop).replace("|", "\\|")]
        lines.append("| " + " | ".join(cells) + " |")
    return label, short, "\n".join(lines) + "\n"


def pages(root):
    """{relative path: text} of the index and every proxy's page."""
    settings = root.find("./ProxyGroup[@name='animgc_settings']/Proxy")
    files = {}
    index = ["# The plugin's reader, writer and filters", ""] + NOTE
    for group in root.findall("ProxyGroup"):
        if group.get("name") == "animgc_settings":
            continue
        for proxy in group:
            label, short, body = proxy_page(group.get("name"), proxy, settings)
            path = "filters/%s.md" % proxy.get("name")
            files[path] = body
            index.append("- [%s](%s): %s" % (label, path, short))
    files["FILTERS.md"] = "\n".join(index) + "\n"
    return files


if __name__ == "__main__":
    target = sys.argv[1] if len(sys.argv) > 1 else HERE
    for path, body in pages(ET.parse(XML).getroot()).items():
        os.makedirs(os.path.dirname(os.path.join(target, path)), exist_ok=True)
        with open(os.path.join(target, path), "w") as out:
            out.write(body)
        print(os.path.join(target, path))
