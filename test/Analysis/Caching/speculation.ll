; RUN: %opt -passes='print<shaderjit-caching>' -disable-output %s \
; RUN:   | FileCheck --match-full-lines %s

; Step 3c: an independent value under dependent control is cached only if it
; can be speculated to its anchor, the nearest dominator outside dependent
; control: safe to execute anywhere, not a phi, with its operands available
; there (or speculated too). Otherwise the reader recomputes it.

; %A and its operand %B move to %entry; the loader stores %A there.
; CHECK-LABEL: Caching for function 'safe':
; CHECK: then:
; CHECK-NEXT: static %B = fadd double %x, 1.000000e+00
; CHECK-NEXT: cache %A = fmul double %B, %x  ; speculated into %entry
; CHECK-NEXT: dynamic R %D = fmul double %A, %p
define double @safe(double "shaderjit.dependent" %p, double "shaderjit.pixel" %x, double %u) {
entry:
  %c = fcmp ogt double %p, 0.0
  br i1 %c, label %then, label %join
then:
  %B = fadd double %x, 1.0
  %A = fmul double %B, %x
  %D = fmul double %A, %p
  br label %join
join:
  %C = phi double [ %D, %then ], [ 0.0, %entry ]
  ret double %C
}

; An sdiv may trap: not speculated, recomputed, and nothing is cached.
; CHECK-LABEL: Caching for function 'trapping':
; CHECK: then:
; CHECK-NEXT: dynamic R %A = sdiv i32 100, %i  ; recomputed: under dependent control and not safe to speculate
; CHECK-NEXT: dynamic R %B = sitofp i32 %A to double  ; recomputed: {{.*}}
; CHECK-NOT: cache {{.*}}
; CHECK: dynamic R ret double %C
define double @trapping(double "shaderjit.dependent" %p, i32 "shaderjit.pixel" %i, double %u) {
entry:
  %c = fcmp ogt double %p, 0.0
  br i1 %c, label %then, label %join
then:
  %A = sdiv i32 100, %i
  %B = sitofp i32 %A to double
  %D = fmul double %B, %p
  br label %join
join:
  %C = phi double [ %D, %then ], [ 0.0, %entry ]
  ret double %C
}

; A phi is never speculated: the reader recomputes %A, so it needs the
; independent branch %A selects by, whose condition %d is speculated.
; CHECK-LABEL: Caching for function 'phi':
; CHECK: region:
; CHECK-NEXT: cache %d = fcmp ogt double %x, 1.000000e+00  ; speculated into %entry
; CHECK-NEXT: static R br i1 %d, label %left, label %inner
; CHECK: inner:
; CHECK-NEXT: dynamic R %A = phi double [ %x, %left ], [ %u, %region ]  ; recomputed: under dependent control and not safe to speculate
define double @phi(double "shaderjit.dependent" %p, double "shaderjit.pixel" %x, double %u) {
entry:
  %c = fcmp ogt double %p, 0.0
  br i1 %c, label %region, label %join
region:
  %d = fcmp ogt double %x, 1.0
  br i1 %d, label %left, label %inner
left:
  br label %inner
inner:
  %A = phi double [ %x, %left ], [ %u, %region ]
  %B = fmul double %A, %p
  br label %join
join:
  %C = phi double [ %B, %inner ], [ 0.0, %entry ]
  ret double %C
}

; A loop-invariant value leaves a divergent loop the same way: its anchor
; lies before the loop.
; CHECK-LABEL: Caching for function 'divergent_loop':
; CHECK: loop:
; CHECK: cache %A = fmul double %x, %x  ; speculated into %entry
define double @divergent_loop(double "shaderjit.dependent" %p, double "shaderjit.pixel" %x, double %u) {
entry:
  %n = fptosi double %p to i32
  br label %loop
loop:
  %i = phi i32 [ 0, %entry ], [ %i1, %loop ]
  %acc = phi double [ %p, %entry ], [ %B, %loop ]
  %A = fmul double %x, %x
  %B = fadd double %acc, %A
  %i1 = add i32 %i, 1
  %cmp = icmp slt i32 %i1, %n
  br i1 %cmp, label %loop, label %exit
exit:
  %R = phi double [ %B, %loop ]
  ret double %R
}
