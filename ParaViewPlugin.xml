<ServerManagerConfiguration>
  <ProxyGroup name="animgc_settings">
    <Proxy name="CompressionSettings" class="vtkAnimGCCompressionSettings">
      <Documentation>The compression properties of the AnimGC writer and of Animation Compression.</Documentation>
      <IntVectorProperty name="Method"
                         command="SetMethod"
                         number_of_elements="1"
                         default_values="3">
        <EnumerationDomain name="enum">
          <Entry value="1" text="PCA" />
          <Entry value="2" text="CPCA" />
          <Entry value="3" text="S-CPCA" />
          <Entry value="4" text="OPCA" />
          <Entry value="5" text="M-OPCA" />
          <Entry value="6" text="G-PCA" />
          <Entry value="7" text="SVD" />
        </EnumerationDomain>
        <Documentation>
          Geometry codec. PCA: principal component analysis of the vertex
          trajectories, uniform quantizer. CPCA: clustered PCA of Sattler et
          al. (random initial centres, clusters by reconstruction error).
          S-CPCA (default): the thesis's subtractive-clustering CPCA (stable
          centres, K-means), with non-uniform bits and block arithmetic
          coding. OPCA: PCA per object, the objects being the connected
          components (thesis chapter 4; small ones merged by
          MinimumObjectPoints). M-OPCA: the objects are tracked across the
          blocks of a sequence whose connectivity changes and each is coded
          once over all its frames; static ones (StaticTolerance) as one
          frame. G-PCA: one PCA over all frames, each padded with zero
          points to the largest block (the thesis's baseline). SVD: the
          spatio-temporally scalable SVD of thesis chapter 3
          (SpatialLayers, TemporalLayers); the reader then shows coarser
          levels of detail on request. The
          clustered methods use BitAllocation, CPCA and S-CPCA
          NumberOfClusters. With the other methods a sequence whose
          connectivity changes is coded block by block (SA-PCA, SA-OPCA,
          ...).
        </Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="EnergyThreshold"
                            command="SetEnergyThreshold"
                            number_of_elements="1"
                            default_values="99.9">
        <DoubleRangeDomain name="range" min="0" max="100" />
        <Documentation>
          Percent of the eigenvalue energy that the kept principal components
          must hold. Used when Components is 0. Higher keeps more components:
          a larger file and a smaller error.
        </Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="Components"
                         command="SetComponents"
                         number_of_elements="1"
                         default_values="0">
        <IntRangeDomain name="range" min="0" max="1000" />
        <Documentation>
          Fixed number of principal components. 0 chooses the number from
          EnergyThreshold.
        </Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="QuantizationBits"
                         command="SetQuantizationBits"
                         number_of_elements="1"
                         default_values="12">
        <IntRangeDomain name="range" min="2" max="24" />
        <Documentation>
          Bits of the uniform quantizer applied to the mean trajectory, the
          eigen-trajectories and the coefficients; with non-uniform
          allocation, the bits of the strongest component (q_1 of eq. 2.15),
          weaker ones getting fewer. Each extra bit halves the quantization
          step.
        </Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="TargetBitsPerVertexFrame"
                            command="SetTargetBitsPerVertexFrame"
                            number_of_elements="1"
                            default_values="0">
        <DoubleRangeDomain name="range" min="0" />
        <Documentation>
          Rate control by size (0 = off): the best file whose bits per vertex
          per frame (the whole file) are at most this, and within 3 % of it
          where the method's steps allow. Searches EnergyThreshold and
          QuantizationBits (and overrides them and Components).
        </Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="TargetKGError"
                            command="SetTargetKGError"
                            number_of_elements="1"
                            default_values="0">
        <DoubleRangeDomain name="range" min="0" />
        <Documentation>
          Rate control by error (0 = off): the smallest file whose KG error
          (percent, docs/METRICS.md) is at most this. Cannot be combined with
          TargetBitsPerVertexFrame.
        </Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="MaxVertexError"
                            command="SetMaxVertexError"
                            number_of_elements="1"
                            default_values="0">
        <DoubleRangeDomain name="range" min="0" />
        <Documentation>
          Absolute error bound (0 = off): no decoded vertex, in any frame, is
          farther than this from its original position. The vertices beyond
          it get quantized corrections stored in the file. Combines with
          TargetKGError, not with TargetBitsPerVertexFrame.
        </Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="ArrayErrorBound"
                            command="SetArrayErrorBound"
                            number_of_elements="1"
                            default_values="0.0001">
        <DoubleRangeDomain name="range" min="0" max="1" />
        <Documentation>
          Largest error of any value of a time-varying floating-point point or
          cell array, as a fraction of that array's value range over the whole
          sequence (0 = every array exact). The default 1e-4 is far below what
          a colour map or a contour shows and well above float32's
          resolution. Integer and id arrays, arrays constant in time, field
          arrays and LosslessArrays are always exact; NaN and Inf stay exact.
        </Documentation>
      </DoubleVectorProperty>
      <StringVectorProperty name="LosslessArrays"
                            command="AddLosslessArray"
                            clean_command="ClearLosslessArrays"
                            repeat_command="1"
                            number_of_elements_per_command="1"
                            panel_visibility="advanced">
        <Documentation>
          Names of point or cell arrays stored exactly whatever
          ArrayErrorBound says.
        </Documentation>
      </StringVectorProperty>
      <StringVectorProperty name="ArrayAbsoluteErrors"
                            command="AddArrayAbsoluteError"
                            clean_command="ClearArrayAbsoluteErrors"
                            repeat_command="1"
                            number_of_elements_per_command="2"
                            element_types="2 1"
                            panel_visibility="advanced">
        <Documentation>
          Pairs of an array name and an absolute error bound (in the array's
          units) that replace ArrayErrorBound for that array, e.g.
          ['Temperature', '0.01'].
        </Documentation>
      </StringVectorProperty>
      <IntVectorProperty name="NumberOfClusters"
                         command="SetNumberOfClusters"
                         number_of_elements="1"
                         default_values="5">
        <IntRangeDomain name="range" min="1" max="255" />
        <Documentation>
          Number of clusters K of CPCA and S-CPCA (the thesis uses 5).
        </Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="BitAllocation"
                         command="SetBitAllocation"
                         number_of_elements="1"
                         default_values="1">
        <EnumerationDomain name="enum">
          <Entry value="0" text="Uniform" />
          <Entry value="1" text="Non-uniform" />
        </EnumerationDomain>
        <Documentation>
          CPCA and S-CPCA: Uniform quantizes every component with
          QuantizationBits; Non-uniform gives component i
          q_1 - ceil(log2(lambda_1 / lambda_i) / 2) bits (eq. 2.15) and drops
          components left with fewer than 2.
        </Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="CoefficientPrediction"
                         command="SetCoefficientPrediction"
                         number_of_elements="1"
                         default_values="2"
                         panel_visibility="advanced">
        <EnumerationDomain name="enum">
          <Entry value="0" text="None" />
          <Entry value="1" text="Parallelogram" />
          <Entry value="2" text="LeastSquares" />
        </EnumerationDomain>
        <Documentation>
          PCA, CPCA, S-CPCA and OPCA: how the quantized PCA coefficients are
          coded, in a traversal of the triangles. LeastSquares (the default)
          predicts each point's coefficient from its neighbours already
          coded, with the weights that fit its coefficients coded before;
          Parallelogram (Coddyac) from the mean of the parallelograms those
          neighbours close. Only the difference from the prediction is
          coded: the decoded geometry is the same as with None, the file
          smaller (LeastSquares 3-6 % below Parallelogram on the reference
          sequences). With LeastSquares, a block that Parallelogram codes
          in fewer bytes is written with it (few components per cluster
          leave the fit little to learn from). None codes the quantization
          levels themselves.
        </Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="RandomSeed"
                         command="SetRandomSeed"
                         number_of_elements="1"
                         default_values="1"
                         panel_visibility="advanced">
        <IntRangeDomain name="range" min="0" max="2147483647" />
        <Documentation>Seed of CPCA's random initial cluster centres (the same seed gives the same file).</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="MinimumObjectPoints"
                         command="SetMinimumObjectPoints"
                         number_of_elements="1"
                         default_values="0"
                         panel_visibility="advanced">
        <IntRangeDomain name="range" min="0" />
        <Documentation>
          OPCA and M-OPCA: connected components with fewer points join the
          nearest larger object (OPCA: of their block, by centroid; M-OPCA:
          present in the same blocks). 0 keeps every component; with OPCA a
          block may hold at most 255 objects.
        </Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="StaticTolerance"
                            command="SetStaticTolerance"
                            number_of_elements="1"
                            default_values="0"
                            panel_visibility="advanced">
        <DoubleRangeDomain name="range" min="0" />
        <Documentation>
          M-OPCA: an object none of whose points ever moves farther than
          this from its first position is stored as one frame. 0: only
          objects that do not move at all.
        </Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="SpatialLayers"
                         command="SetSpatialLayers"
                         number_of_elements="1"
                         default_values="8"
                         panel_visibility="advanced">
        <IntRangeDomain name="range" min="1" max="16" />
        <Documentation>
          SVD: spatial layers of the file. Layer 1 is the coarsest mesh;
          each higher layer adds back the centres of patches of valence 3-6
          that one decimation pass removed.
        </Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="TemporalLayers"
                         command="SetTemporalLayers"
                         number_of_elements="1"
                         default_values="4"
                         panel_visibility="advanced">
        <IntRangeDomain name="range" min="1" max="16" />
        <Documentation>
          SVD: temporal layers of the file. Layer 1 holds every
          2^(TemporalLayers-1)-th frame; each higher layer doubles the frame
          rate.
        </Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="QualityLayers"
                         command="SetQualityLayers"
                         number_of_elements="1"
                         default_values="0"
                         panel_visibility="advanced">
        <IntRangeDomain name="range" min="0" max="16" />
        <Documentation>
          SVD: refinement bit planes stored after the layers. Each halves the
          quantization step of every stored value, so a file cut between
          planes still plays at full resolution with a coarser quality.
          0 (default): none.
        </Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="Threads"
                         command="SetThreads"
                         number_of_elements="1"
                         default_values="0"
                         panel_visibility="advanced">
        <IntRangeDomain name="range" min="0" max="256" />
        <Documentation>
          Threads the encoder's analysis and coding run on. 0 (default): one
          per core (in a parallel run, the cores shared out among the
          processes). The file is the same bytes whatever the number.
        </Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="FramesPerWindow"
                         command="SetFramesPerWindow"
                         number_of_elements="1"
                         default_values="0"
                         panel_visibility="advanced">
        <IntRangeDomain name="range" min="0" max="1073741824" />
        <Documentation>
          Frames the writer holds before it codes them: a sequence longer
          than a window is coded as windows of this many frames, each a block
          of the file with its own basis, encoded while the time steps are
          read, so memory follows the window, not the sequence. Rate and
          error targets hold in every window, so for the whole file.
          0 (default): the most frames that fit MemoryBudget; the whole
          sequence (one block, as without windows) when it fits. Not used by
          M-OPCA and G-PCA, which code every block together. A parallel write
          (pvbatch, pvserver) windows each process's piece with this setting
          alone: MemoryBudget is not applied there.
        </Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="MemoryBudget"
                            command="SetMemoryBudget"
                            number_of_elements="1"
                            default_values="0"
                            panel_visibility="advanced">
        <DoubleRangeDomain name="range" min="0" max="1073741824" />
        <Documentation>
          With FramesPerWindow 0: the memory (MiB) a window of frames and its
          encode may take, counted as 7 times the window's raw bytes (the
          writer's measured peak). 0 (default): half the machine's memory.
        </Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="ShareCoefficients"
                         command="SetShareCoefficients"
                         number_of_elements="1"
                         default_values="0"
                         panel_visibility="advanced">
        <BooleanDomain name="bool" />
        <Documentation>
          PCA with windows (FramesPerWindow or MemoryBudget cut the sequence):
          the writer reads the time steps twice. The first sweep sketches the
          whole sequence's motion (a Frequent Directions sketch, up to 5 KiB
          per point at its peak, at most a quarter of MemoryBudget); in the
          second the first window codes those directions as its coefficients
          and every later window of the same mesh codes only its mean and
          eigen-trajectories against them, so the file is about one block's
          (0.79-1.03 times on the reference animations at TargetKGError 0.5,
          where independent windows cost 1.4-3.6 times one block). With TargetKGError or no target, in a serial write; a
          bit-rate target, MaxVertexError, other methods, a parallel write and
          the compression filter code the windows on their own. Off by
          default: the input is read once.
        </Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="PreservePointOrder"
                         command="SetPreservePointOrder"
                         number_of_elements="1"
                         default_values="1"
                         panel_visibility="advanced">
        <BooleanDomain name="bool" />
        <Documentation>
          On (the default), the file keeps the input's point and cell order,
          storing the permutation of the connectivity coder (Draco's
          Edgebreaker). Off, points and triangles are stored in the coder's
          order: the connectivity costs several times less, and the reader
          outputs that order, so compare against the original with the
          Animation Compression filter rather than by point index. Only
          triangle meshes are reordered.
        </Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="SubtractiveRadius"
                            command="SetSubtractiveRadius"
                            number_of_elements="1"
                            default_values="0.6325"
                            panel_visibility="advanced">
        <DoubleRangeDomain name="range" min="0.000001" max="100" />
        <Documentation>
          S-CPCA's subtractive clustering radius r_a, in units of the
          normalized trajectory space (eq. 2.9); r_b = 1.414 r_a.
        </Documentation>
      </DoubleVectorProperty>
    </Proxy>
  </ProxyGroup>

  <ProxyGroup name="sources">
    <SourceProxy name="AnimGCSeriesReader"
                 class="vtkAnimGCSeriesReader"
                 label="AnimGC Series Reader">
      <Documentation short_help="A time series of VTK XML files, read ahead on every core."
                     long_help="A .pvd's files read ahead on every core, for a time sweep.">
        Gives the file of the requested time step, as ParaView's PVD reader
        does for a one-part collection, and reads the files after it at the
        same time, one XML reader per thread, while a sweep (the AnimGC
        writer's) moves forward; it holds at most two files per thread. The
        animgc command line uses it for a .pvd of VTK XML files.
      </Documentation>
      <StringVectorProperty name="FileNames"
                            command="AddFileName"
                            clean_command="RemoveAllFileNames"
                            repeat_command="1"
                            number_of_elements_per_command="1"
                            animateable="0"
                            panel_visibility="never">
        <FileListDomain name="files" />
        <Documentation>The files, one per time step, in time order (.vtp, .vtu, .vti, .vtr, .vts, .pvtu, ...).</Documentation>
      </StringVectorProperty>
      <DoubleVectorProperty name="TimeValues"
                            command="AddTimeValue"
                            clean_command="RemoveAllTimeValues"
                            repeat_command="1"
                            number_of_elements_per_command="1"
                            panel_visibility="never">
        <Documentation>The files' time values, strictly increasing; none: 0, 1, 2, ...</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="TimestepValues"
                            information_only="1">
        <TimeStepsInformationHelper />
        <Documentation>The time steps the reader publishes.</Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="Threads"
                         command="SetThreads"
                         number_of_elements="1"
                         default_values="0">
        <IntRangeDomain name="range" min="0" max="256" />
        <Documentation>Reading threads; 0 (default): one per core.</Documentation>
      </IntVectorProperty>
    </SourceProxy>

    <SourceProxy name="AnimGCReader"
                 class="vtkAnimGCReader"
                 label="AnimGC Reader">
      <Documentation short_help="Read an AnimGC compressed animation (.agc)."
                     long_help="Reads a time-varying mesh compressed by AnimGC.">
        Reads a .agc file written by AnimGC and plays it back frame by frame.
        The original time values are published as time steps; the file's
        basis is decoded once and each frame is reconstructed on request.
        The output has the original data type (polygonal data or
        unstructured grid), point order, connectivity and data arrays.
      </Documentation>
      <StringVectorProperty name="FileName"
                            command="SetFileName"
                            animateable="0"
                            number_of_elements="1"
                            panel_visibility="never">
        <FileListDomain name="files" />
        <Documentation>The .agc file to read.</Documentation>
      </StringVectorProperty>
      <IntVectorProperty name="SpatialLayer"
                         command="SetSpatialLayer"
                         number_of_elements="1"
                         default_values="0">
        <IntRangeDomain name="range" min="0" max="16" />
        <Documentation>
          SVD files: the spatial level of detail, 1 (the coarsest mesh) up to
          the file's SpatialLayers; 0 shows every layer the file holds. A
          coarser layer outputs its points on its simplified triangles, with
          the point arrays and OriginalPointId (cell arrays are left out).
          Switching is immediate: the file is decoded once.
        </Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="TemporalLayer"
                         command="SetTemporalLayer"
                         number_of_elements="1"
                         default_values="0">
        <IntRangeDomain name="range" min="0" max="16" />
        <Documentation>
          SVD files: the temporal level of detail, 1 (every
          2^(TemporalLayers-1)-th frame) up to the file's TemporalLayers; 0
          shows every frame the file holds. The time steps list only the
          chosen layer's frames.
        </Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="NumberOfSpatialLayers"
                         command="GetNumberOfSpatialLayers"
                         information_only="1">
        <SimpleIntInformationHelper />
        <Documentation>Spatial layers of the file's SVD geometry (1 for other methods).</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="NumberOfTemporalLayers"
                         command="GetNumberOfTemporalLayers"
                         information_only="1">
        <SimpleIntInformationHelper />
        <Documentation>Temporal layers of the file's SVD geometry (1 for other methods).</Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="TimestepValues"
                            information_only="1"
                            repeatable="1">
        <TimeStepsInformationHelper />
        <Documentation>The time values stored in the file.</Documentation>
      </DoubleVectorProperty>
      <Hints>
        <ReaderFactory extensions="agc"
                       file_description="AnimGC Compressed Animation" />
      </Hints>
    </SourceProxy>
  </ProxyGroup>

  <ProxyGroup name="writers">
    <WriterProxy name="AnimGCWriter"
                 class="vtkAnimGCWriter"
                 base_proxygroup="writers"
                 supports_parallel="1"
                 label="AnimGC Compressed Animation">
      <Documentation short_help="Compress all time steps into an AnimGC file (.agc).">
        Visits every time step of the input, compresses the geometry with
        the chosen method and stores connectivity, time values and all other
        arrays losslessly in one .agc file. The file is written to a
        temporary name and renamed, so a failed save never leaves a partial
        file. With several processes (pvbatch, pvserver), each keeps its
        piece of the points (identified by global point ids) and the
        pieces are compressed together (PCA, CPCA, S-CPCA, OPCA or SVD, at
        a rate or to a target); the first process writes the file.
      </Documentation>
      <InputProperty name="Input" command="SetInputConnection">
        <ProxyGroupDomain name="groups">
          <Group name="sources" />
          <Group name="filters" />
        </ProxyGroupDomain>
        <DataTypeDomain name="input_type">
          <DataType value="vtkPointSet" />
          <DataType value="vtkImageData" />
          <DataType value="vtkRectilinearGrid" />
          <DataType value="vtkCompositeDataSet" />
        </DataTypeDomain>
        <Documentation>
          The time series to compress: every time step is read. Meshes
          (vtkPolyData, vtkUnstructuredGrid), structured grids (image,
          rectilinear, structured) and composite datasets of them (multiblock,
          partitioned collection as Exodus and CGNS readers give, partitioned)
          are read back as the same type, with the same blocks and block names.
          Other types (AMR, hyper tree grids, tables) are refused by name.
        </Documentation>
      </InputProperty>
      <StringVectorProperty name="FileName"
                            command="SetFileName"
                            number_of_elements="1">
        <Documentation>The file to write.</Documentation>
      </StringVectorProperty>
      <SubProxy command="SetSettings">
        <Proxy name="Settings" proxygroup="animgc_settings" proxyname="CompressionSettings" />
        <ExposedProperties>
          <Property name="Method" />
          <Property name="EnergyThreshold" />
          <Property name="Components" />
          <Property name="QuantizationBits" />
          <Property name="TargetBitsPerVertexFrame" />
          <Property name="TargetKGError" />
          <Property name="MaxVertexError" />
          <Property name="ArrayErrorBound" />
          <Property name="LosslessArrays" />
          <Property name="ArrayAbsoluteErrors" />
          <Property name="NumberOfClusters" />
          <Property name="BitAllocation" />
          <Property name="CoefficientPrediction" />
          <Property name="RandomSeed" />
          <Property name="SubtractiveRadius" />
          <Property name="PreservePointOrder" />
          <Property name="MinimumObjectPoints" />
          <Property name="StaticTolerance" />
          <Property name="SpatialLayers" />
          <Property name="TemporalLayers" />
          <Property name="QualityLayers" />
          <Property name="Threads" />
          <Property name="FramesPerWindow" />
          <Property name="MemoryBudget" />
          <Property name="ShareCoefficients" />
        </ExposedProperties>
      </SubProxy>
      <StringVectorProperty name="ExcludePointArrays"
                            command="AddExcludedPointArray"
                            clean_command="ClearExcludedPointArrays"
                            repeat_command="1"
                            number_of_elements_per_command="1"
                            panel_visibility="advanced">
        <Documentation>
          Names of point arrays to leave out of the file. Empty (the
          default) keeps every array.
        </Documentation>
      </StringVectorProperty>
      <StringVectorProperty name="ExcludeCellArrays"
                            command="AddExcludedCellArray"
                            clean_command="ClearExcludedCellArrays"
                            repeat_command="1"
                            number_of_elements_per_command="1"
                            panel_visibility="advanced">
        <Documentation>
          Names of cell arrays to leave out of the file. Empty (the default)
          keeps every array.
        </Documentation>
      </StringVectorProperty>
      <StringVectorProperty name="ExcludeFieldArrays"
                            command="AddExcludedFieldArray"
                            clean_command="ClearExcludedFieldArrays"
                            repeat_command="1"
                            number_of_elements_per_command="1"
                            panel_visibility="advanced">
        <Documentation>
          Names of field arrays to leave out of the file. Empty (the default)
          keeps every array.
        </Documentation>
      </StringVectorProperty>
      <IntVectorProperty name="AppendSteps"
                         command="SetAppendSteps"
                         number_of_elements="1"
                         default_values="0"
                         panel_visibility="advanced">
        <BooleanDomain name="bool" />
        <Documentation>
          In situ (Catalyst, pvbatch): each write adds the input's current
          step to the file instead of visiting every time step, so that a
          running simulation can hand its steps over one by one. Each window
          of FramesPerWindow steps (which must be set) is encoded and
          appended when it is full; the file on disk is complete after every
          window, and a run that stops keeps the windows written.
          FinishAppending (or deleting the writer) appends the last, partial
          window. The time of a step is its data time, else the time asked
          for. One process; not with M-OPCA or G-PCA.
        </Documentation>
      </IntVectorProperty>
      <Property name="FinishAppending" command="FinishAppending" panel_visibility="never">
        <Documentation>
          With AppendSteps: appends the last, partial window and ends the
          file; the next write starts a new file.
        </Documentation>
      </Property>
      <IntVectorProperty name="NumberOfWindowsAppended" command="GetNumberOfWindowsAppended" information_only="1">
        <SimpleIntInformationHelper />
        <Documentation>With AppendSteps: the windows the file holds so far.</Documentation>
      </IntVectorProperty>
      <IdTypeVectorProperty name="CompressedBytes" command="GetCompressedBytes" information_only="1">
        <SimpleIdTypeInformationHelper />
        <Documentation>Size of the last file written, in bytes.</Documentation>
      </IdTypeVectorProperty>
      <DoubleVectorProperty name="AchievedBitsPerVertexFrame" command="GetBitsPerVertexFrame" information_only="1">
        <SimpleDoubleInformationHelper />
        <Documentation>The last file's bits per vertex per frame (the whole file).</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="AchievedGeometryBitsPerVertexFrame" command="GetGeometryBitsPerVertexFrame"
                            information_only="1">
        <SimpleDoubleInformationHelper />
        <Documentation>The last file's geometry chunks alone, in bits per vertex per frame.</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="CompressionRatio" command="GetCompressionRatio" information_only="1">
        <SimpleDoubleInformationHelper />
        <Documentation>How many times smaller the last file is than the raw float32 coordinates (96 bits per vertex-frame).</Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="NumberOfComponentsUsed" command="GetNumberOfComponentsUsed" information_only="1">
        <SimpleIntInformationHelper />
        <Documentation>Principal components the last file keeps (summed over clusters and blocks).</Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="SelectedEnergyThreshold" command="GetSelectedEnergyThreshold" information_only="1">
        <SimpleDoubleInformationHelper />
        <Documentation>The energy threshold rate control chose for the last file.</Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="SelectedQuantizationBits" command="GetSelectedQuantizationBits" information_only="1">
        <SimpleIntInformationHelper />
        <Documentation>The quantization bits rate control chose for the last file.</Documentation>
      </IntVectorProperty>
      <IdTypeVectorProperty name="CorrectedVertices" command="GetCorrectedVertices" information_only="1">
        <SimpleIdTypeInformationHelper />
        <Documentation>Vertex-frames the last file corrects to meet MaxVertexError.</Documentation>
      </IdTypeVectorProperty>
      <IntVectorProperty name="TargetMet" command="GetTargetMet" information_only="1">
        <SimpleIntInformationHelper />
        <Documentation>1 when the last file met its rate-control target (or had none).</Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="AchievedKGError" command="GetKGError" information_only="1">
        <SimpleDoubleInformationHelper />
        <Documentation>The last file's KG error against its input, in percent, as the encoder measured it on the decoded file (the per-frame-centroid form; NaN after a parallel write).</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="AchievedKGErrorTemporalMean" command="GetKGErrorTemporalMean" information_only="1">
        <SimpleDoubleInformationHelper />
        <Documentation>The same KG error with the thesis's mean frame over all frames (NaN after a parallel write).</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="AchievedMaxError" command="GetMaxError" information_only="1">
        <SimpleDoubleInformationHelper />
        <Documentation>The last file's largest vertex distance from its input over all frames, in the data's units (NaN after a parallel write).</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="AchievedRMSError" command="GetRMSError" information_only="1">
        <SimpleDoubleInformationHelper />
        <Documentation>The root mean square of the last file's vertex distances over all vertices and frames (NaN after a parallel write).</Documentation>
      </DoubleVectorProperty>
      <PropertyGroup label="Compression">
        <Property name="Method" />
        <Property name="EnergyThreshold" />
        <Property name="Components" />
        <Property name="QuantizationBits" />
        <Property name="NumberOfClusters" />
        <Property name="BitAllocation" />
        <Property name="CoefficientPrediction" />
        <Property name="RandomSeed" />
        <Property name="SubtractiveRadius" />
        <Property name="PreservePointOrder" />
        <Property name="MinimumObjectPoints" />
        <Property name="StaticTolerance" />
        <Property name="SpatialLayers" />
        <Property name="TemporalLayers" />
        <Property name="QualityLayers" />
        <Property name="Threads" />
        <Property name="FramesPerWindow" />
        <Property name="MemoryBudget" />
        <Property name="ShareCoefficients" />
      </PropertyGroup>
      <PropertyGroup label="Rate control">
        <Property name="TargetBitsPerVertexFrame" />
        <Property name="TargetKGError" />
        <Property name="MaxVertexError" />
      </PropertyGroup>
      <PropertyGroup label="Arrays">
        <Property name="ArrayErrorBound" />
        <Property name="LosslessArrays" />
        <Property name="ArrayAbsoluteErrors" />
      </PropertyGroup>
      <Hints>
        <Property name="Input" show="0" />
        <Property name="FileName" show="0" />
        <WriterFactory extensions="agc"
                       file_description="AnimGC Compressed Animation" />
      </Hints>
    </WriterProxy>
  </ProxyGroup>

  <ProxyGroup name="filters">
    <SourceProxy name="AnimationCompression"
                 class="vtkAnimationCompression"
                 label="Animation Compression">
      <Documentation short_help="Compress a mesh animation and show the reconstruction and its error."
                     long_help="Compresses all time steps and outputs the decoded reconstruction with a per-vertex error field.">
        Compresses every time step of the input exactly as saving to .agc
        would, decodes the bytes again and outputs, for each time, the
        reconstruction with the point array ReconstructionError (distance of
        each vertex from its original position) and the field data
        BitsPerVertexFrame, GeometryBitsPerVertexFrame, CompressedBytes,
        CompressionRatio, KGError, KGErrorTemporalMean, MaxError, RMSError
        and NumberOfComponents. The first update visits every time step;
        later times come from a cache until the input or a property changes.
        With several processes, the pieces (with global point ids) are
        compressed together (PCA, CPCA, S-CPCA, OPCA or SVD, at a rate or
        to a target) and each process shows its own points.
      </Documentation>
      <InputProperty name="Input" command="SetInputConnection">
        <ProxyGroupDomain name="groups">
          <Group name="sources" />
          <Group name="filters" />
        </ProxyGroupDomain>
        <DataTypeDomain name="input_type">
          <DataType value="vtkPointSet" />
          <DataType value="vtkImageData" />
          <DataType value="vtkRectilinearGrid" />
          <DataType value="vtkCompositeDataSet" />
        </DataTypeDomain>
        <Documentation>A time series of meshes with fixed connectivity; a composite or structured input is compressed as one mesh of its blocks (point and cell array BlockIndex).</Documentation>
      </InputProperty>
      <SubProxy command="SetSettings">
        <Proxy name="Settings" proxygroup="animgc_settings" proxyname="CompressionSettings" />
        <ExposedProperties>
          <Property name="Method" />
          <Property name="EnergyThreshold" />
          <Property name="Components" />
          <Property name="QuantizationBits" />
          <Property name="TargetBitsPerVertexFrame" />
          <Property name="TargetKGError" />
          <Property name="MaxVertexError" />
          <Property name="ArrayErrorBound" />
          <Property name="LosslessArrays" />
          <Property name="ArrayAbsoluteErrors" />
          <Property name="NumberOfClusters" />
          <Property name="BitAllocation" />
          <Property name="CoefficientPrediction" />
          <Property name="RandomSeed" />
          <Property name="SubtractiveRadius" />
          <Property name="PreservePointOrder" />
          <Property name="MinimumObjectPoints" />
          <Property name="StaticTolerance" />
          <Property name="SpatialLayers" />
          <Property name="TemporalLayers" />
          <Property name="QualityLayers" />
          <Property name="Threads" />
          <Property name="FramesPerWindow" />
          <Property name="MemoryBudget" />
        </ExposedProperties>
      </SubProxy>
      <PropertyGroup label="Compression">
        <Property name="Method" />
        <Property name="EnergyThreshold" />
        <Property name="Components" />
        <Property name="QuantizationBits" />
        <Property name="NumberOfClusters" />
        <Property name="BitAllocation" />
        <Property name="CoefficientPrediction" />
        <Property name="RandomSeed" />
        <Property name="SubtractiveRadius" />
        <Property name="PreservePointOrder" />
        <Property name="MinimumObjectPoints" />
        <Property name="StaticTolerance" />
        <Property name="SpatialLayers" />
        <Property name="TemporalLayers" />
        <Property name="QualityLayers" />
        <Property name="Threads" />
        <Property name="FramesPerWindow" />
        <Property name="MemoryBudget" />
      </PropertyGroup>
      <PropertyGroup label="Rate control">
        <Property name="TargetBitsPerVertexFrame" />
        <Property name="TargetKGError" />
        <Property name="MaxVertexError" />
      </PropertyGroup>
      <PropertyGroup label="Arrays">
        <Property name="ArrayErrorBound" />
        <Property name="LosslessArrays" />
        <Property name="ArrayAbsoluteErrors" />
      </PropertyGroup>
      <Hints>
        <ShowInMenu category="AnimGC" />
      </Hints>
    </SourceProxy>
    <SourceProxy name="AnimationDistortion"
                 class="vtkAnimationDistortion"
                 label="Animation Distortion">
      <Documentation short_help="Measure how a reconstructed mesh animation differs from the original."
                     long_help="KG error, ARMS, MSE, SNR, STED, AISTED and DMPD, globally, per frame and per vertex.">
        Compares two time series with the same points, connectivity and time
        steps: Original and Reconstructed (for example a .pvd series and the
        .agc file made from it). The first update visits every time step of
        both. Output 0 is the original with the per-vertex fields
        VertexError, STEDSpatial, STEDTemporal, AISTEDSpatial,
        AISTEDTemporal, DMPDRoughness, DMPDSpeed and DMPDAngle of the current
        time, and the global metrics as field data; output 1 is a one-row
        table of the global metrics (KGError, KGErrorTemporalMean, ARMS, RMS,
        MaxError, MSE, SNR, STED, STEDSpatial, STEDTemporal, AISTED,
        MEESpatial, MEETemporal, AISTEDWeight, DMPD, SWSPD, SPPD, APD);
        output 2 a table with one row per frame. Definitions:
        docs/METRICS.md. With several processes, the filter asks for ghost
        cells, sums over the pieces (each point and edge counted once) and
        gives every process the whole mesh's metrics and its own points'
        fields; AHD is serial only.
      </Documentation>
      <InputProperty name="Original" port_index="0" command="SetInputConnection">
        <ProxyGroupDomain name="groups">
          <Group name="sources" />
          <Group name="filters" />
        </ProxyGroupDomain>
        <DataTypeDomain name="input_type">
          <DataType value="vtkPointSet" />
          <DataType value="vtkImageData" />
          <DataType value="vtkRectilinearGrid" />
          <DataType value="vtkCompositeDataSet" />
        </DataTypeDomain>
        <Documentation>The reference time series (a composite or structured one is measured as one mesh of its blocks).</Documentation>
      </InputProperty>
      <InputProperty name="Reconstructed" port_index="1" command="SetInputConnection">
        <ProxyGroupDomain name="groups">
          <Group name="sources" />
          <Group name="filters" />
        </ProxyGroupDomain>
        <DataTypeDomain name="input_type">
          <DataType value="vtkPointSet" />
          <DataType value="vtkImageData" />
          <DataType value="vtkRectilinearGrid" />
          <DataType value="vtkCompositeDataSet" />
        </DataTypeDomain>
        <Documentation>The time series to judge, with the same points, cells and time steps (and the same blocks).</Documentation>
      </InputProperty>
      <IntVectorProperty name="TopologicalDistance"
                            command="SetTopologicalDistance"
                            number_of_elements="1"
                            default_values="1">
        <IntRangeDomain name="range" min="1" max="10" />
        <Documentation>STED's topological distance d: the neighbourhood n_e(i, d) of vertex i holds the edges whose two end points lie within d edges of i (eq. 5.16-5.17).</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="TemporalWindow"
                            command="SetTemporalWindow"
                            number_of_elements="1"
                            default_values="5">
        <IntRangeDomain name="range" min="1" max="1000" />
        <Documentation>STED's temporal window w: a vertex's speed s_t is the mean length of its temporal edges within w frames on either side (eq. 5.20).</Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="TemporalEdgeOffset"
                            command="SetTemporalEdgeOffset"
                            number_of_elements="1"
                            default_values="0.0003" panel_visibility="advanced">
        <DoubleRangeDomain name="range" min="1e-12" max="1" />
        <Documentation>STED's d_t (eq. 5.19): added to every temporal edge so that static vertices do not give zero lengths.</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="TemporalWeight"
                            command="SetTemporalWeight"
                            number_of_elements="1"
                            default_values="9.144e-05" panel_visibility="advanced">
        <DoubleRangeDomain name="range" min="0" max="1000000.0" />
        <Documentation>STED's weight c of the temporal part (eq. 5.23). The default is the value the thesis uses, quoted from the STED paper, so results compare with its tables; see docs/METRICS.md.</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="AISTEDWeight"
                            command="SetAISTEDWeight"
                            number_of_elements="1"
                            default_values="-1" panel_visibility="advanced">
        <DoubleRangeDomain name="range" min="-1" max="1" />
        <Documentation>AISTED's spatial weight w (eq. 5.62). Negative (the default): w = N_e / (N_e + N_v), eq. 5.63.</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="RoughnessConstant"
                            command="SetRoughnessConstant"
                            number_of_elements="1"
                            default_values="0.002" panel_visibility="advanced">
        <DoubleRangeDomain name="range" min="0" max="1000000.0" />
        <Documentation>DMPD's C_r (eq. 5.28).</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="SpeedConstant"
                            command="SetSpeedConstant"
                            number_of_elements="1"
                            default_values="0.002" panel_visibility="advanced">
        <DoubleRangeDomain name="range" min="0" max="1000000.0" />
        <Documentation>DMPD's C_s (eq. 5.33).</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="AngleConstant"
                            command="SetAngleConstant"
                            number_of_elements="1"
                            default_values="0.09817477042468103" panel_visibility="advanced">
        <DoubleRangeDomain name="range" min="0" max="10" />
        <Documentation>DMPD's C_a, pi/32 (eq. 5.36).</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="SpeedThreshold1"
                            command="SetSpeedThreshold1"
                            number_of_elements="1"
                            default_values="0.01" panel_visibility="advanced">
        <DoubleRangeDomain name="range" min="0" max="1000000.0" />
        <Documentation>DMPD's Th_1 on the vertex speed (eq. 5.29).</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="SpeedThreshold2"
                            command="SetSpeedThreshold2"
                            number_of_elements="1"
                            default_values="0.05" panel_visibility="advanced">
        <DoubleRangeDomain name="range" min="0" max="1000000.0" />
        <Documentation>DMPD's Th_2 on the vertex speed (eq. 5.29).</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="SlowSpeedWeight"
                            command="SetSlowSpeedWeight"
                            number_of_elements="1"
                            default_values="1.0" panel_visibility="advanced">
        <DoubleRangeDomain name="range" min="0" max="1000000.0" />
        <Documentation>DMPD's w_1^s, the roughness weight of slow vertices (eq. 5.29).</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="FastSpeedWeight"
                            command="SetFastSpeedWeight"
                            number_of_elements="1"
                            default_values="0.3" panel_visibility="advanced">
        <DoubleRangeDomain name="range" min="0" max="1000000.0" />
        <Documentation>DMPD's w_2^s, the roughness weight of fast vertices (eq. 5.29).</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="FramePoolingExponent"
                            command="SetFramePoolingExponent"
                            number_of_elements="1"
                            default_values="10" panel_visibility="advanced">
        <DoubleRangeDomain name="range" min="0" max="1000" />
        <Documentation>DMPD's pw (eq. 5.31): larger weights the worst frames more.</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="RoughnessWeight"
                            command="SetRoughnessWeight"
                            number_of_elements="1"
                            default_values="0.4" panel_visibility="advanced">
        <DoubleRangeDomain name="range" min="0" max="1" />
        <Documentation>DMPD's w_1, weight of SWSPD (eq. 5.24).</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="SpeedWeight"
                            command="SetSpeedWeight"
                            number_of_elements="1"
                            default_values="0.5" panel_visibility="advanced">
        <DoubleRangeDomain name="range" min="0" max="1" />
        <Documentation>DMPD's w_2, weight of SPPD (eq. 5.24).</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="AngleWeight"
                            command="SetAngleWeight"
                            number_of_elements="1"
                            default_values="0.1" panel_visibility="advanced">
        <DoubleRangeDomain name="range" min="0" max="1" />
        <Documentation>DMPD's w_3, weight of APD (eq. 5.24).</Documentation>
      </DoubleVectorProperty>
      <PropertyGroup label="STED">
        <Property name="TopologicalDistance" />
        <Property name="TemporalWindow" />
        <Property name="TemporalEdgeOffset" />
        <Property name="TemporalWeight" />
      </PropertyGroup>
      <IntVectorProperty name="ComputeAHD"
                         command="SetComputeAHD"
                         number_of_elements="1"
                         default_values="0"
                         panel_visibility="advanced">
        <BooleanDomain name="bool" />
        <Documentation>
          Also compute AHD, the average over frames of the symmetric
          Hausdorff distance between the two vertex sets (eq. 5.2-5.4), with a
          grid nearest-vertex search; adds the global AHD and the per-frame
          HausdorffDistance.
        </Documentation>
      </IntVectorProperty>
      <PropertyGroup label="AISTED">
        <Property name="AISTEDWeight" />
      </PropertyGroup>
      <PropertyGroup label="Hausdorff">
        <Property name="ComputeAHD" />
      </PropertyGroup>
      <PropertyGroup label="DMPD">
        <Property name="RoughnessConstant" />
        <Property name="SpeedConstant" />
        <Property name="AngleConstant" />
        <Property name="SpeedThreshold1" />
        <Property name="SpeedThreshold2" />
        <Property name="SlowSpeedWeight" />
        <Property name="FastSpeedWeight" />
        <Property name="FramePoolingExponent" />
        <Property name="RoughnessWeight" />
        <Property name="SpeedWeight" />
        <Property name="AngleWeight" />
      </PropertyGroup>
      <OutputPort name="Distortion" index="0" />
      <OutputPort name="Metrics" index="1" />
      <OutputPort name="PerFrame" index="2" />
      <Hints>
        <ShowInMenu category="AnimGC" />
      </Hints>
    </SourceProxy>
    <SourceProxy name="AnimationSegmentation"
                 class="vtkAnimationSegmentation"
                 label="Animation Segmentation">
      <Documentation short_help="Find the isomorphic blocks and the objects of a mesh animation."
                     long_help="Temporal segmentation into isomorphic blocks, objects per block, objects tracked across blocks, static objects.">
        Visits every time step of the input once. A new block starts
        whenever the point count, the cell count or the connectivity changes
        (compared exactly). The objects of a block are its connected
        components; they are tracked across blocks by shape and nearness, so
        an object that leaves and comes back keeps its UniqueObjectId.
        Output 0 is the input at the current time with point arrays
        ObjectId, UniqueObjectId and StaticObject, cell array ObjectId and
        field data BlockId; output 1 is a table with one row per block
        (BlockId, FirstTimeIndex, LastTimeIndex, NumberOfPoints,
        NumberOfCells, NumberOfObjects). With several processes, the objects
        are merged across the pieces (by global point ids) and numbered as
        in a serial run; the connectivity must then stay fixed and
        MinimumObjectPoints be 0.
      </Documentation>
      <InputProperty name="Input" command="SetInputConnection">
        <ProxyGroupDomain name="groups">
          <Group name="sources" />
          <Group name="filters" />
        </ProxyGroupDomain>
        <DataTypeDomain name="input_type">
          <DataType value="vtkPolyData" />
          <DataType value="vtkUnstructuredGrid" />
        </DataTypeDomain>
        <Documentation>The time series to segment; its connectivity may change between time steps.</Documentation>
      </InputProperty>
      <DoubleVectorProperty name="StaticTolerance"
                            command="SetStaticTolerance"
                            number_of_elements="1"
                            default_values="0">
        <DoubleRangeDomain name="range" min="0" />
        <Documentation>
          An object is static (StaticObject = 1) when none of its points ever
          moves farther than this from its position in the object's first
          frame. 0: only objects that do not move at all.
        </Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="MinimumObjectPoints"
                         command="SetMinimumObjectPoints"
                         number_of_elements="1"
                         default_values="0">
        <IntRangeDomain name="range" min="0" />
        <Documentation>
          Connected components with fewer points join the nearest larger
          object of their block (by the distance between their centroids,
          averaged over the block's frames), as the thesis's M-OPCA merges
          small objects. 0 keeps every component.
        </Documentation>
      </IntVectorProperty>
      <OutputPort name="Segmentation" index="0" />
      <OutputPort name="Blocks" index="1" />
      <Hints>
        <ShowInMenu category="AnimGC" />
      </Hints>
    </SourceProxy>
  </ProxyGroup>
</ServerManagerConfiguration>
