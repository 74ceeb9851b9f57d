"""docs/FILTERS.md and docs/filters/ are what docs/make_filter_pages.py makes of the current
ParaViewPlugin.xml, and every property there is documented, every number
has a domain (the GUI's promise of issue 8)."""
import os
import subprocess
import sys
import tempfile
import unittest
import xml.etree.ElementTree as ET

ROOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..")


class FilterPages(unittest.TestCase):
    def test_the_pages_are_current(self):
        with tempfile.TemporaryDirectory() as scratch:
            done = subprocess.run([sys.executable, os.path.join(ROOT, "docs", "make_filter_pages.py"), scratch],
                                  check=True, capture_output=True, text=True)
            made = [os.path.relpath(p, scratch) for p in done.stdout.split()]
            self.assertIn("FILTERS.md", made)
            self.assertGreaterEqual(len(made), 6)  # the index, reader, writer and three filters
            for path in made:
                with open(os.path.join(scratch, path)) as a, open(os.path.join(ROOT, "docs", path)) as b:
                    self.assertEqual(a.read(), b.read(), "run python3 docs/make_filter_pages.py and commit docs/")

    def test_every_property_is_documented_with_a_domain(self):
        root = ET.parse(os.path.join(ROOT, "ParaViewPlugin.xml")).getroot()
        for proxy in root.iter():
            if proxy.tag not in ("Proxy", "SourceProxy", "WriterProxy") or proxy.get("class") is None:
                continue
            for prop in proxy:
                if not prop.tag.endswith("Property") or prop.get("panel_visibility") == "never":
                    continue
                where = "%s.%s" % (proxy.get("name"), prop.get("name"))
                doc = prop.find("Documentation")
                self.assertTrue(doc is not None and (doc.text or "").strip(), where + " has no documentation")
                if prop.tag in ("IntVectorProperty", "DoubleVectorProperty") and prop.get("information_only") != "1":
                    domains = [d for d in prop if d.tag.endswith("Domain")]
                    self.assertTrue(domains, where + " has no domain")


def core_value(path, pattern):
    """The first group of pattern in the Core header at Core/animgc/<path>."""
    import re

    with open(os.path.join(ROOT, "Core", "animgc", *path)) as header:
        return re.search(pattern, header.read()).group(1)


def xml_properties(tag, name):
    root = ET.parse(os.path.join(ROOT, "ParaViewPlugin.xml")).getroot()
    return [p for p in root.iter(tag) if p.get("name") == name]


class NamesAppearOnce(unittest.TestCase):
    def test_no_property_is_exposed_or_grouped_twice(self):
        root = ET.parse(os.path.join(ROOT, "ParaViewPlugin.xml")).getroot()
        for listing in list(root.iter("ExposedProperties")) + list(root.iter("PropertyGroup")):
            names = [p.get("name") for p in listing.iter("Property")]
            self.assertEqual(sorted(names), sorted(set(names)), "a name twice in %s" % listing.tag)


class RangesMirrorTheCore(unittest.TestCase):
    """The XML's domains for the rate settings are the GUI's copy of the
    ranges the Core declares once (Core/animgc/Rate.h)."""

    def test_quantization_bits_domain_is_the_core_range(self):
        import re

        with open(os.path.join(ROOT, "Core", "animgc", "Rate.h")) as header:
            text = header.read()
        core = [int(re.search(r"constexpr int %s = (\d+);" % name, text).group(1))
                for name in ("MinimumQuantizationBits", "MaximumQuantizationBits")]
        root = ET.parse(os.path.join(ROOT, "ParaViewPlugin.xml")).getroot()
        domains = [p.find("IntRangeDomain") for p in root.iter("IntVectorProperty") if p.get("name") == "QuantizationBits"]
        self.assertTrue(domains)
        for domain in domains:
            self.assertEqual([int(domain.get("min")), int(domain.get("max"))], core)

    def test_array_error_bound_domain_and_default_are_the_core_ones(self):
        default, maximum = [float(core_value(("methods", "ArrayBounds.h"),
                                             r"static constexpr double %s = ([0-9.e-]+);" % name))
                            for name in ("DefaultRelative", "MaximumRelative")]
        properties = xml_properties("DoubleVectorProperty", "ArrayErrorBound")
        self.assertTrue(properties)
        for p in properties:
            self.assertEqual(float(p.get("default_values")), default)
            domain = p.find("DoubleRangeDomain")
            self.assertEqual([float(domain.get("min")), float(domain.get("max"))], [0.0, maximum])

    def test_coefficient_prediction_default_and_entries_are_the_cores(self):
        import re

        with open(os.path.join(ROOT, "Core", "animgc", "methods", "CoefficientPrediction.h")) as header:
            values = {name: int(value) for name, value in
                      re.findall(r"^  (\w+) = (\d+),", header.read(), re.M)}
        with open(os.path.join(ROOT, "Core", "animgc", "methods", "EncoderOptions.h")) as header:
            default = re.search(r"CoefficientPrediction Prediction = CoefficientPrediction::(\w+);",
                                header.read()).group(1)
        root = ET.parse(os.path.join(ROOT, "ParaViewPlugin.xml")).getroot()
        properties = [p for p in root.iter("IntVectorProperty") if p.get("name") == "CoefficientPrediction"]
        self.assertTrue(properties)
        for p in properties:
            self.assertEqual(int(p.get("default_values")), values[default])
            entries = {e.get("text"): int(e.get("value")) for e in p.find("EnumerationDomain")}
            self.assertEqual(entries, values)

    def test_threads_domain_and_default_are_the_cores(self):
        maximum = int(core_value(("parallel", "Threads.h"), r"constexpr int MaximumThreads = (\d+);"))
        default = int(core_value(("methods", "EncoderOptions.h"), r"int Threads = (\d+);"))
        properties = xml_properties("IntVectorProperty", "Threads")
        self.assertTrue(properties)
        for p in properties:
            self.assertEqual(int(p.get("default_values")), default)
            domain = p.find("IntRangeDomain")
            self.assertEqual([int(domain.get("min")), int(domain.get("max"))], [0, maximum])

if __name__ == "__main__":
    unittest.main()
