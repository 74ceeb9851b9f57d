// Conversions between VTK datasets and the Core's types: cells, points and
// arrays of a frame into a Sequence, decoded frames back into VTK points and
// arrays, composite inputs flattened. Not wrapped: it speaks Core types.
#ifndef vtkAnimGCConversion_h
#define vtkAnimGCConversion_h

#include "AnimGCBridgeModule.h"

#include "animgc/Sequence.h"
#include "animgc/file/FileReader.h"

#include <vtkSmartPointer.h>

#include <cstdint>
#include <memory>
#include <set>
#include <string>
#include <vector>

class vtkAbstractArray;
class vtkDataArray;
class vtkDataObject;
class vtkDataSetAttributes;
class vtkInformation;
class vtkDataArray;
class vtkPointSet;
class vtkPoints;

namespace animgc
{
namespace bridge
{

/// Names of arrays the user chose to leave out of the file.
struct ArrayExclusions
{
  std::set<std::string> Point;
  std::set<std::string> Cell;
  std::set<std::string> Field;
};

/// Cells of a vtkPolyData or vtkUnstructuredGrid; throws InputError otherwise.
ANIMGCBRIDGE_EXPORT Topology ToTopology(vtkPointSet* data);

/// Whether ToTopology(data) == cells, compared in place without a copy
/// (false for data ToTopology refuses).
ANIMGCBRIDGE_EXPORT bool SameCells(vtkPointSet* data, const Topology& cells);

/// The points of data as 3 * N doubles.
ANIMGCBRIDGE_EXPORT std::vector<double> PointCoordinates(vtkPointSet* data);

/// Adds data as the next frame of builder. Arrays that cannot be stored
/// (bit arrays, variant arrays) are reported in skipped.
ANIMGCBRIDGE_EXPORT void AddFrame(SequenceBuilder& builder, vtkPointSet* data, double time,
  const ArrayExclusions& excluded, std::vector<std::string>& skipped);
/// structure: the dataset tree data was flattened from (null for a plain mesh).
ANIMGCBRIDGE_EXPORT void AddFrame(BlockSequenceBuilder& builder, vtkPointSet* data, double time,
  const ArrayExclusions& excluded, std::vector<std::string>& skipped, std::shared_ptr<const TreeNode> structure = nullptr);

/// Adds data's points and cells as the next frame of builder, without arrays.
ANIMGCBRIDGE_EXPORT void AddGeometryFrame(SequenceBuilder& builder, vtkPointSet* data, double time);

/// The VTK data type of a stored element type.
ANIMGCBRIDGE_EXPORT int ToVTKType(ScalarType type);

/// The point and cell arrays of data that a file can store.
ANIMGCBRIDGE_EXPORT std::vector<std::pair<ArrayInfo, ArrayValues>> PointAndCellArrays(vtkPointSet* data);

/// The values of a numeric VTK array whose layout info describes.
ANIMGCBRIDGE_EXPORT ArrayValues ValuesOf(const ArrayInfo& info, vtkDataArray* array);

/// A VTK array holding values with the layout in info.
ANIMGCBRIDGE_EXPORT vtkSmartPointer<vtkAbstractArray> ToVTKArray(const ArrayInfo& info, const ArrayValues& values);

/// An empty dataset of the stored kind with the stored connectivity.
ANIMGCBRIDGE_EXPORT vtkSmartPointer<vtkPointSet> NewDataSetWithTopology(const CompressedSequence& sequence);
ANIMGCBRIDGE_EXPORT vtkSmartPointer<vtkPointSet> NewDataSetWithTopology(const Topology& cells);

/// The decoded geometry of frame f of a file, with what the reader attaches.
ANIMGCBRIDGE_EXPORT vtkSmartPointer<vtkPoints> FramePoints(const CompressedSequence& block, std::int64_t f);
/// The same for some points of an SVD block (a spatial layer's), from its decoded layers.
ANIMGCBRIDGE_EXPORT vtkSmartPointer<vtkPoints> LayerPoints(
  const CompressedSequence& block, const std::vector<std::int64_t>& points, std::int64_t f);

/// The positions xyz (3 per point) as the block's point type; point k goes
/// to index position[k], or k without positions.
ANIMGCBRIDGE_EXPORT vtkSmartPointer<vtkPoints> DecodedPoints(
  const CompressedSequence& block, const std::vector<double>& xyz, const std::vector<std::size_t>* position = nullptr);

/// Attaches array as the given attribute role (ArrayInfo::Role) or plain array.
ANIMGCBRIDGE_EXPORT void AttachArray(vtkDataSetAttributes* attributes, vtkAbstractArray* array, std::uint8_t role);

/// Opens an input port to what FlattenInput (vtkAnimGCStructure.h) takes:
/// point sets, image and rectilinear data, composite datasets.
ANIMGCBRIDGE_EXPORT void RequireMeshOrComposite(vtkInformation* portInfo);

/// Restricts an input port to vtkPolyData and vtkUnstructuredGrid.
ANIMGCBRIDGE_EXPORT void RequirePolyDataOrUnstructuredGrid(vtkInformation* portInfo);

} // namespace bridge
} // namespace animgc

#endif
