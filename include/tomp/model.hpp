// SPDX-License-Identifier: Apache-2.0
// Umbrella header of the model module: the expression language, its compiler and the tape.
#pragma once

#include "tomp/model/expression.hpp"
#include "tomp/model/tape.hpp"
#include "tomp/model/tape_builder.hpp"
