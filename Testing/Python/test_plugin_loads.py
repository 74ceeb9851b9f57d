"""The plugin loads from an explicit path, as in the README, and registers its proxies."""
import os
import unittest

import animgc_test
from paraview import servermanager
from paraview.simple import LoadPlugin


class PluginLoads(unittest.TestCase):
    def test_proxies_are_registered(self):
        LoadPlugin(os.environ["ANIMGC_PLUGIN"], remote=False, ns=globals())
        pxm = servermanager.ProxyManager()
        for group, name in (("sources", "AnimGCReader"), ("writers", "AnimGCWriter"),
                            ("filters", "AnimationCompression")):
            self.assertIsNotNone(pxm.GetPrototypeProxy(group, name), name)
        self.assertIn("AnimationCompression", globals())

    def test_filter_shows_the_settings_defaults(self):
        """The filter exposes the settings sub-proxy with the XML's defaults
        (which VTK.DefaultsMirrorCore ties to the Core's)."""
        import xml.etree.ElementTree as ET
        from paraview import simple
        xml = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "ParaViewPlugin.xml")
        tree = ET.parse(xml)
        settings = next(p for p in tree.iter("Proxy") if p.get("name") == "CompressionSettings")
        shown_names = {e.get("name") for e in next(p for p in tree.iter("SourceProxy")
                                                   if p.get("name") == "AnimationCompression").iter("Property")}
        proxy = simple.AnimationCompression(Input=simple.Sphere())
        checked = 0
        writer_only = []
        for prop in settings:
            default = prop.get("default_values")
            if prop.tag not in ("IntVectorProperty", "DoubleVectorProperty") or default is None:
                continue
            if prop.get("name") not in shown_names:
                writer_only.append(prop.get("name"))
                continue
            entries = {e.get("value"): e.get("text") for e in prop.iter("Entry")}
            expected = entries[default] if entries else float(default)
            shown = getattr(proxy, prop.get("name"))
            self.assertEqual(shown, expected, prop.get("name"))
            checked += 1
        self.assertGreater(checked, 15)
        # The writer's second sweep of the time steps: the filter has none.
        self.assertEqual(writer_only, ["ShareCoefficients"])

if __name__ == "__main__":
    animgc_test.main()
