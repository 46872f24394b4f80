// Placeholder: filled by the energy test family.
#include <gtest/gtest.h>
