#pragma once
// The flexdyn C++ library (docs/cpp.md): load or build a model, edit it by key path, run it
// and read its result files.

#include "flexdyn/io/model_document.hpp"
#include "flexdyn/io/model_reader.hpp"
#include "flexdyn/io/result_table.hpp"
#include "flexdyn/model/model.hpp"
#include "flexdyn/run.hpp"
