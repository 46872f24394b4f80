// Placeholder: filled by the impacts test family.
#include <gtest/gtest.h>
