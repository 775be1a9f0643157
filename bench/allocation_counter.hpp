#pragma once
// Heap allocations made so far by this program: allocation_counter.cpp replaces the global
// operator new with one that counts, so a benchmark can show that a step allocates nothing.
namespace dunes::bench {
long heap_allocations();
} // namespace dunes::bench
