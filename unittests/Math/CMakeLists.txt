# The math library's accuracy (tools/shaderjit-ulp), a test per function:
# within 1 ULP of MPFR on 500,000 inputs plus the special values of C99
# Annex F. The full measurement (10,000,000 inputs each) is in docs/math.md.
if(TARGET shaderjit-ulp)
  foreach(fn exp log pow sin cos tan asin acos atan atan2)
    add_test(NAME MathUlp.${fn}
      COMMAND shaderjit-ulp --count 500000 --function ${fn} --threads 2)
    set_tests_properties(MathUlp.${fn} PROPERTIES TIMEOUT 120)
  endforeach()
endif()
