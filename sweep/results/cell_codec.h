// The codecs of a cell's typed values (sweep/config/result_schema.h): its
// row of atlas.csv, its status text, and its binary form in a tile. Each is
// driven by the schema's table, so a new column needs no change here.
//
//   atlas::CellResult cell(/*samples=*/4);
//   std::string header = atlas::CsvHeader(cell.columns());
//   std::string row = atlas::FormatCsvRow(cell);
//   std::string bytes;
//   atlas::EncodeCell(cell, &bytes);
#ifndef ATLAS_SWEEP_RESULTS_CELL_CODEC_H_
#define ATLAS_SWEEP_RESULTS_CELL_CODEC_H_

#include <cstddef>
#include <string>
#include <string_view>

#include "sweep/config/result_schema.h"

namespace atlas {

// atlas.csv: the per-panel and per-cell columns of `columns` (a row: those
// of its cell's) in table order, components as name_1…name_3; doubles with
// %.17g so that they read back bit for bit.
std::string CsvHeader(const ResultColumns& columns);
std::string FormatCsvRow(const CellResult& cell);
// The number of values in a row of atlas.csv.
int CsvColumnCount(const ResultColumns& columns);

// The status text of a cell ("ok", "balance:off;blowup:1/4", …) from its
// status bits and counts.
std::string StatusText(const CellResult& cell);

// The binary form of a cell in a tile: each slot of the cell's columns
// little-endian by its column's type (int32 for integers, categories and
// masks, IEEE binary64 for doubles), per-cell slots then sample by sample.
std::size_t EncodedCellSize(int samples, const ResultColumns& columns);
void EncodeCell(const CellResult& cell, std::string* out);
// Reads one cell of `samples` samples and `columns` from `bytes` at *offset
// (advanced); false with the reason if the bytes do not hold a valid cell.
bool DecodeCell(std::string_view bytes, std::size_t* offset, int samples,
                const ResultColumns& columns, CellResult* cell, std::string* error);

}  // namespace atlas

#endif  // ATLAS_SWEEP_RESULTS_CELL_CODEC_H_
