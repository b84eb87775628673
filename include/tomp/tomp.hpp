// SPDX-License-Identifier: Apache-2.0
// The whole public API of tomp in one include.
#pragma once

#include "tomp/ad.hpp"
#include "tomp/assert.hpp"
#include "tomp/control.hpp"
#include "tomp/error.hpp"
#include "tomp/linalg.hpp"
#include "tomp/loader.hpp"
#include "tomp/model.hpp"
#include "tomp/nlp.hpp"
#include "tomp/ocp.hpp"
#include "tomp/ode.hpp"
#include "tomp/version.hpp"
