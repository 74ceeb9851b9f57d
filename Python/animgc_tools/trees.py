"""A reader's output as its leaves: for comparing an input with its decoded
file block by block (the same tree, names, types, counts and arrays)."""
import numpy as np
from vtkmodules.util import numpy_support
from vtkmodules.vtkCommonDataModel import vtkCompositeDataSet


def _name(parent, i):
    if parent.HasMetaData(i) and parent.GetMetaData(i).Has(vtkCompositeDataSet.NAME()):
        return parent.GetMetaData(i).Get(vtkCompositeDataSet.NAME())
    return None


def leaves(data, path=()):
    """[(path, leaf)]: path is the (class, name) of every node down to the
    leaf; a null block is a leaf None."""
    if data is None or data.IsA("vtkDataSet"):
        return [(path + ((data.GetClassName() if data else None, None),), data)]
    out = []
    if data.IsA("vtkPartitionedDataSetCollection"):
        children = [(data.GetPartitionedDataSet(i), _name(data, i)) for i in range(data.GetNumberOfPartitionedDataSets())]
    elif data.IsA("vtkPartitionedDataSet"):
        children = [(data.GetPartitionAsDataObject(i), _name(data, i)) for i in range(data.GetNumberOfPartitions())]
    else:
        children = [(data.GetBlock(i), _name(data, i)) for i in range(data.GetNumberOfBlocks())]
    for child, name in children:
        for sub_path, leaf in leaves(child, ()):
            out.append((path + ((data.GetClassName(), name),) + sub_path, leaf))
    if not children:
        out.append((path + ((data.GetClassName(), None),), "no children"))
    return out


def arrays(leaf):
    """{(association, name): numpy array} of a leaf's point, cell and field arrays."""
    out = {}
    for where, data in (("point", leaf.GetPointData()), ("cell", leaf.GetCellData()), ("field", leaf.GetFieldData())):
        for a in range(data.GetNumberOfArrays()):
            array = data.GetAbstractArray(a)
            if array.IsA("vtkDataArray"):
                out[(where, array.GetName())] = numpy_support.vtk_to_numpy(array)
            else:
                out[(where, array.GetName())] = np.array([array.GetValue(i) for i in range(array.GetNumberOfValues())])
    return out


def points(leaf):
    if leaf.IsA("vtkPointSet") and leaf.GetPoints() is not None:
        return numpy_support.vtk_to_numpy(leaf.GetPoints().GetData())
    return np.array([leaf.GetPoint(i) for i in range(leaf.GetNumberOfPoints())]).reshape(-1, 3)
