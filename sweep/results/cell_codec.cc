#include "sweep/results/cell_codec.h"

#include <bit>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <stdexcept>

namespace atlas {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// True for the types held as int32 on disk.
bool IsInteger(ValueType type) { return type != ValueType::kFloat64; }

void AppendNumber(double value, std::string* out) {
  char text[40];
  std::snprintf(text, sizeof text, "%.17g", value);
  *out += text;
}

// An integer-valued slot as int32 (missing: kMissingInt32); false if the
// value is neither missing nor an int32.
bool ToInt32(double value, std::int32_t* out) {
  if (std::isnan(value)) {
    *out = kMissingInt32;
    return true;
  }
  if (!(value >= -2147483646.0 && value <= 2147483647.0) || value != std::floor(value)) {
    return false;
  }
  *out = static_cast<std::int32_t>(value);
  return true;
}

void PutLittleEndian(std::uint64_t bits, int bytes, std::string* out) {
  for (int k = 0; k < bytes; ++k) out->push_back(static_cast<char>((bits >> (8 * k)) & 0xFF));
}

std::uint64_t GetLittleEndian(std::string_view bytes, std::size_t offset, int size) {
  std::uint64_t bits = 0;
  for (int k = 0; k < size; ++k) {
    bits |= static_cast<std::uint64_t>(static_cast<unsigned char>(bytes[offset + k])) << (8 * k);
  }
  return bits;
}

bool ValidCode(const ColumnDescriptor& c, std::int32_t code) {
  if (code == kMissingInt32) return true;
  if (c.type == ValueType::kCategory) {
    for (const FlagMeaning& f : c.flags) {
      if (f.value == code) return true;
    }
    return false;
  }
  if (c.type == ValueType::kFlagMask) {
    std::int32_t all = 0;
    for (const FlagMeaning& f : c.flags) all |= f.value;
    return code >= 0 && (code & ~all) == 0;
  }
  // A plain integer: what ToInt32 encodes, so whatever is decoded encodes
  // again (INT32_MIN, below the missing value, is no value).
  return code > kMissingInt32;
}

// Calls f(descriptor, slot) for every column of `columns` in the given
// storage, in table order (the slots of the others are skipped).
template <typename F>
void ForEachSlotColumn(bool per_sample, const ResultColumns& columns, F&& f) {
  int slot = 0;
  for (const ColumnDescriptor& c : kResultColumns) {
    if (IsPerSample(c) != per_sample) continue;
    if (columns.Has(c)) f(c, slot);
    slot += c.components;
  }
}

std::string CountText(const CellResult& cell, ColumnId count) {
  const double value = cell.Get(count);
  return std::isnan(value) ? "?" : std::to_string(static_cast<long long>(value));
}

}  // namespace

std::string CsvHeader(const ResultColumns& columns) {
  std::string header;
  for (const ColumnDescriptor& c : kResultColumns) {
    if (IsPerSample(c) || !columns.Has(c)) continue;
    for (int k = 0; k < c.components; ++k) {
      if (!header.empty()) header += ',';
      header += ComponentName(c, k);
    }
  }
  return header;
}

int CsvColumnCount(const ResultColumns& columns) {
  int count = 0;
  for (const ColumnDescriptor& c : kResultColumns) {
    if (!IsPerSample(c) && columns.Has(c)) count += c.components;
  }
  return count;
}

std::string StatusText(const CellResult& cell) {
  const double status = cell.Get(Col("status"));
  std::string text;
  const std::string samples = std::to_string(cell.samples());
  for (const FlagMeaning& f : kStatusFlags) {
    if (!HasFlag(status, f.meaning)) continue;
    if (!text.empty()) text += ';';
    const std::string_view m = f.meaning;
    if (m == "analytic_off") text += "analytic:off";
    if (m == "balance_off") text += "balance:off";
    if (m == "indicators_off") text += "indicators:off";
    if (m == "balance_unmatched_starts") {
      text += "balance:unmatched_starts=" + CountText(cell, Col("balance_unmatched_starts"));
    }
    if (m == "balance_undecided_stability") {
      text += "balance:undecided_stability=" + CountText(cell, Col("n_staude_undecided")) + "/" +
              CountText(cell, Col("n_staude"));
    }
    if (m == "blowup") text += "blowup:" + CountText(cell, Col("n_blowup")) + "/" + samples;
    if (m == "off_surface") {
      text += "off_surface:" + CountText(cell, Col("n_off_surface")) + "/" + samples;
    }
  }
  return text.empty() ? "ok" : text;
}

std::string FormatCsvRow(const CellResult& cell) {
  std::string row;
  const std::span<const double> slots = cell.cell_slots();
  ForEachSlotColumn(false, cell.columns(), [&](const ColumnDescriptor& c, int slot) {
    for (int k = 0; k < c.components; ++k) {
      if (slot + k > 0) row += ',';
      const double value = slots[static_cast<std::size_t>(slot + k)];
      switch (c.type) {
        case ValueType::kFloat64:
          AppendNumber(value, &row);
          break;
        case ValueType::kInt32:
          row += std::isnan(value) ? "nan" : std::to_string(static_cast<long long>(value));
          break;
        case ValueType::kCategory:
          row += CategoryMeaning(ColumnId{static_cast<int>(&c - kResultColumns)}, value);
          break;
        case ValueType::kFlagMask:
          row += StatusText(cell);
          break;
      }
    }
  });
  return row;
}

std::size_t EncodedCellSize(int samples, const ResultColumns& columns) {
  std::size_t bytes = 0;
  for (const ColumnDescriptor& c : kResultColumns) {
    if (!columns.Has(c)) continue;
    const std::size_t each = static_cast<std::size_t>(c.components) * (IsInteger(c.type) ? 4 : 8);
    bytes += IsPerSample(c) ? each * static_cast<std::size_t>(samples) : each;
  }
  return bytes;
}

void EncodeCell(const CellResult& cell, std::string* out) {
  auto encode = [&](std::span<const double> slots, bool per_sample) {
    ForEachSlotColumn(per_sample, cell.columns(), [&](const ColumnDescriptor& c, int slot) {
      for (int k = 0; k < c.components; ++k) {
        const double value = slots[static_cast<std::size_t>(slot + k)];
        if (IsInteger(c.type)) {
          std::int32_t code = 0;
          if (!ToInt32(value, &code) || !ValidCode(c, code)) {
            throw std::logic_error("column '" + ComponentName(c, k) + "' holds " +
                                   std::to_string(value) + ", not a value of its type");
          }
          PutLittleEndian(static_cast<std::uint32_t>(code), 4, out);
        } else {
          PutLittleEndian(std::bit_cast<std::uint64_t>(value), 8, out);
        }
      }
    });
  };
  encode(cell.cell_slots(), false);
  for (int s = 0; s < cell.samples(); ++s) {
    encode(cell.sample_slots().subspan(static_cast<std::size_t>(s) * kSampleSlots, kSampleSlots),
           true);
  }
}

bool DecodeCell(std::string_view bytes, std::size_t* offset, int samples,
                const ResultColumns& columns, CellResult* cell, std::string* error) {
  if (bytes.size() < *offset || bytes.size() - *offset < EncodedCellSize(samples, columns)) {
    *error = "truncated cell";
    return false;
  }
  CellResult result(samples, columns);
  bool ok = true;
  auto decode = [&](std::span<double> slots, bool per_sample) {
    ForEachSlotColumn(per_sample, columns, [&](const ColumnDescriptor& c, int slot) {
      for (int k = 0; k < c.components; ++k) {
        double& value = slots[static_cast<std::size_t>(slot + k)];
        if (IsInteger(c.type)) {
          const auto code = static_cast<std::int32_t>(
              static_cast<std::uint32_t>(GetLittleEndian(bytes, *offset, 4)));
          *offset += 4;
          if (!ValidCode(c, code) && ok) {
            *error = "column '" + ComponentName(c, k) + "': " + std::to_string(code) +
                     " is not a value of its type";
            ok = false;
          }
          value = code == kMissingInt32 ? kNaN : code;
        } else {
          value = std::bit_cast<double>(GetLittleEndian(bytes, *offset, 8));
          *offset += 8;
        }
      }
    });
  };
  decode(result.cell_slots(), false);
  for (int s = 0; s < samples; ++s) {
    decode(result.sample_slots().subspan(static_cast<std::size_t>(s) * kSampleSlots, kSampleSlots),
           true);
  }
  if (!ok) return false;
  *cell = std::move(result);
  return true;
}

}  // namespace atlas
