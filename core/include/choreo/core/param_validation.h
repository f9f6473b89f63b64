// Scene values: parsing their text form and validating them against a factory's schema.
#pragma once

#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "choreo/sdk/params.h"
#include "choreo/sdk/status.h"

namespace choreo::core {

/// Parses the text form of a value as defaults and example configurations write it: numbers
/// ("4", "1e-3"), booleans ("true", "false", "True", "False"), vectors and lists ("(0, 0, -9.81)",
/// "[1, 2]", "[(0, 0, 1), (1, 0, 0)]"), rows ("[[0, 1], [2, 3]]": a Grid, unless every row is
/// three long), dicts ("{'time': 0, 'height': 1}": a Record), lists of dicts (a RecordList),
/// object references ("@chain"), strings (anything else, or quoted). Numbers come back as int64_t
/// when written without a point or exponent.
sdk::Result<sdk::Value> ParseValueText(std::string_view text);

/// Rows of numbers as a raw value: a list of 3-vectors when every row is three long (a VEC3_LIST
/// or an N × 3 GRID accepts it), otherwise a Grid; an error names the first row whose length
/// differs from row 0's. The one rule for scene text and Python's nested lists.
sdk::Result<sdk::Value> RowsValue(const std::vector<std::vector<double>>& rows);

/// Checks one raw value against one schema entry and converts it to the schema's type (an int
/// where a real is expected, a 3-element list where a vec3 is). The error is one line naming the
/// parameter, the bad value and what is allowed, with a hint where one helps; inside records,
/// grids and tagged values it says where ("parameter 'keyframes'[2].time = -1 is out of range
/// [0, 1e+06]", "parameter 'heights'[1][0] = ...", "parameter 'shape'.circle.radius = ...").
sdk::Result<sdk::Value> ValidateValue(const ChoreoParamSpec& spec, const sdk::Value& raw);

/// The default of a schema entry, parsed and validated; an error for a required parameter.
sdk::Result<sdk::Value> DefaultValue(const ChoreoParamSpec& spec);

/// Validates every raw value of one object against `schema` and fills in defaults. Appends one
/// message per problem to `problems` (unknown keys with the nearest valid key, wrong types,
/// out-of-range values, bad choices, missing required parameters) and returns the parameters that
/// did validate.
sdk::Params ValidateParams(const ChoreoParamSpec* schema, uint32_t count,
                           const std::map<std::string, sdk::Value>& raw,
                           std::vector<std::string>& problems);

/// Parses "key=value key=value" (example configurations) into raw values.
sdk::Result<std::map<std::string, sdk::Value>> ParseKeyValues(std::string_view text);

}  // namespace choreo::core
