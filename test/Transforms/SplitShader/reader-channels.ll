; RUN: %opt -passes=shaderjit-split -S %s | FileCheck %s

; Green alone depends on %p. The loader returns the whole colour; the reader
; computes green only and leaves the other components poison (the kernel
; does not store them).

; CHECK-LABEL: define internal { double, double, double } @test.loader(
; CHECK: %D = insertvalue { double, double, double } %C, double %x, 2
; CHECK-NEXT: ret { double, double, double } %D

; CHECK-LABEL: define internal { double, double, double } @test.reader(
; CHECK: %B.cached = load double
; CHECK-NEXT: %G = fmul double %B.cached, %p
; CHECK-NEXT: [[RGB:%.*]] = insertvalue { double, double, double } poison, double %G, 1
; CHECK-NEXT: ret { double, double, double } [[RGB]]

define { double, double, double } @test(double "shaderjit.dependent" %p, double "shaderjit.pixel" %x, double %u) {
entry:
  %B = fmul double %x, %x
  %G = fmul double %B, %p
  %A = insertvalue { double, double, double } poison, double %B, 0
  %C = insertvalue { double, double, double } %A, double %G, 1
  %D = insertvalue { double, double, double } %C, double %x, 2
  ret { double, double, double } %D
}
