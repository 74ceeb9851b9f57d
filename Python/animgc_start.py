"""A faster `import paraview.simple` for the animgc command line.

ParaView 5.11's simple module documents each of its ~480 generated
functions with ProxyNamespace.getDocumentation, which scans the proxy
definitions from the start for every name: about 0.8 s of the command's
start, more than the whole encode of a small sequence. Here the scan is
done once per namespace into a name -> definition index; a name the index
lacks (a plugin loaded since) rebuilds it, and a name still missing goes
to ParaView's own method, which raises as before. Only documentation
strings come from the index: proxies are still created by ParaView's
lookup. Call before anything imports paraview.simple (docs/DECISIONS.md,
"Command-line start").
"""
from paraview import servermanager

_INDEX = "_animgc_documentation_index"


def _definitions_by_name(namespace):
    """{python name: XML definition} of a namespace, the first definition of
    a name winning as in ProxyNamespace._findProxy."""
    index = {}
    definitions = namespace.session.GetProxyDefinitionManager()
    for group in namespace.xmlGroups:
        items = servermanager.ProxyDefinitionIterator(
            definitions.NewSingleGroupIterator(group, definitions.ALL_DEFINITIONS))
        for item in items:
            xml = item["xml"]
            if xml.GetAttribute("name"):
                name = namespace._getPyName(xml=xml)
            else:
                name = namespace._getPyName(proxyname=items.GetProxyName())
            index.setdefault(name, xml)
    return index


def documentation_from_index(namespace, name):
    """What ProxyNamespace.getDocumentation returns, from the index."""
    index = namespace.__dict__.get(_INDEX)  # __dict__: the namespace's __getattr__ makes proxy classes
    if index is None or name not in index:
        index = namespace.__dict__[_INDEX] = _definitions_by_name(namespace)
    if name not in index:
        return ORIGINAL_DOCUMENTATION(namespace, name)
    doc = index[name].FindNestedElementByName("Documentation")
    return doc.GetCharacterData() if doc and doc.GetCharacterData() else ""


# None on a ParaView whose ProxyNamespace differs: then nothing is replaced.
ORIGINAL_DOCUMENTATION = getattr(servermanager, "ProxyNamespace", None) and \
    getattr(servermanager.ProxyNamespace, "_getPyName", None) and \
    getattr(servermanager.ProxyNamespace, "getDocumentation", None)


def index_proxy_documentation():
    """Makes ProxyNamespace.getDocumentation use the index (idempotent);
    returns whether it does."""
    if ORIGINAL_DOCUMENTATION is None:
        return False
    servermanager.ProxyNamespace.getDocumentation = documentation_from_index
    return True
