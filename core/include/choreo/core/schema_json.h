// The one JSON form of parameter schemas and values, shared by `choreo plugins --json` and
// Python's choreo.plugins() / Handle.schema() (which json.loads this text), so the two never
// disagree.
#pragma once

#include <string>
#include <vector>

#include "choreo/core/plugin_registry.h"
#include "choreo/sdk/params.h"

namespace choreo::core {

/// `s` as a JSON string literal, quotes included, control characters escaped.
std::string JsonString(const std::string& s);

/// `x` as a JSON number that reads back to the same double; `null` for NaN and infinities.
std::string JsonNumber(double x);

/// A value as JSON: numbers, booleans, strings; vectors, lists and grid rows as arrays; records
/// as objects; a tagged value as the one-key object {tag: value}; an object reference as its
/// name (null when unset).
std::string ValueJson(const sdk::Value& value);

/// One schema entry as a JSON object: name, type, unit, doc, live, required; min and max for
/// numeric types; choices (an array) for ENUM; object_kind for OBJECT; fields for RECORD and
/// RECORD_LIST; alternatives for TAGGED; count (RECORD_LIST) and rows, cols (GRID) as
/// {"min": n, "max": n or null}; default (null when required or invalid).
std::string ParamSpecJson(const ChoreoParamSpec& spec);

/// A schema (an object's or a factory's) as a JSON array of ParamSpecJson objects.
std::string SchemaJson(const ChoreoParamSpec* specs, uint32_t count);

/// One factory: id, kind, plugin, version, file, summary, params, example and example_objects
/// (null when the factory declares none).
std::string FactoryJson(const FactoryInfo& factory);

/// Every factory, as a JSON array in the order given, one factory per line.
std::string FactoriesJson(const std::vector<const FactoryInfo*>& factories);

/// The lowercase name of a kind ("simulator", "motion_filter", ...).
const char* KindName(ChoreoKind kind);

}  // namespace choreo::core
