#pragma once
/// @file
/// Sparse-solve scaling study (issue 7). Placeholder interface: being written.
namespace walkrun {}
