choreo_add_plugin(balance
  SOURCES plugin.cc static_balance.cc static_balance.h
  TESTS   tests/static_balance_test.cc static_balance.cc)
