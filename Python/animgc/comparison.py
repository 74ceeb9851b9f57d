"""Comparing sequences: every metric of the Animation Distortion filter."""
from paraview import servermanager, simple

from .errors import UserError, VTKErrors
from .inputs import open_input


def compare(original, reconstructed, **properties):
    """Every global metric of the Animation Distortion filter, as a dict.

    KGError (%), KGErrorTemporalMean, ARMS, RMS, MaxError, MSE, SNR, STED,
    AISTED, DMPD, ... (docs/METRICS.md); properties go to the filter (for
    example ComputeAHD=1)."""
    a, b = open_input(original), open_input(reconstructed)
    with VTKErrors() as errors:
        distortion = simple.AnimationDistortion(Original=a, Reconstructed=b, **properties)
        distortion.UpdatePipeline()
        table = servermanager.Fetch(distortion, idx=1)
        metrics = {}
        for c in range(table.GetNumberOfColumns()):
            column = table.GetColumn(c)
            if column.GetNumberOfTuples() > 0:
                metrics[column.GetName()] = column.GetTuple1(0)
        simple.Delete(distortion)
    if errors.messages or not metrics:
        raise UserError(errors.first() or "the two inputs cannot be compared")
    return metrics


def blocks(source):
    """The blocks of a composite input as ParaView's selectors name them
    (/Root/block_1, ...: what Extract Block takes), with their point
    counts at the first time step; an empty list for a single dataset."""
    proxy = open_input(source)
    times = list(proxy.TimestepValues) if proxy.TimestepValues else [0.0]
    proxy.UpdatePipeline(times[0])
    information = proxy.GetDataInformation().DataInformation
    hierarchy = information.GetHierarchy()
    if hierarchy is None or information.GetCompositeDataSetType() == -1:
        return []
    leaves = []

    def walk(node, path):
        children = hierarchy.GetChildNodes(node, False)
        if not children:
            leaves.append(path)
        for child in children:
            walk(child, path + "/" + hierarchy.GetNodeName(child))
    walk(0, "/Root")
    return leaves
