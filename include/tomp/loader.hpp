// SPDX-License-Identifier: Apache-2.0
// Umbrella header of the loader module: problem files (TOML) as ocp and nlp problems.
#pragma once

#include "tomp/loader/problem_file.hpp"
