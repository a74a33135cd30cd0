; RUN: %opt -passes=shaderjit-pixel-strips -S %s | FileCheck %s

; PixelStrips.cpp: the pixel loop walks strips of 64 pixels around a shader
; loop whose trip count is the same for every pixel; each block's per-pixel
; work becomes a loop over the strip's lanes, the loop's running sum lives
; in a slot array, and the input is loaded again where it is used rather
; than passed through a slot.

; CHECK-LABEL: define void @uniform_loop(
; CHECK: entry:
; CHECK-NEXT: %sum.slot = alloca [64 x double]
; CHECK-NOT: alloca
; CHECK: pixel:
; CHECK-NEXT: %idx = phi i64 [ %begin, %entry ], [ %idx.next, %latch.strip ]
; CHECK-NEXT: [[LEFT:%.*]] = sub i64 %end, %idx
; CHECK-NEXT: %lanes = call i64 @llvm.smin.i64(i64 [[LEFT]], i64 64)
; CHECK-NEXT: br label %pixel.lanes
; CHECK: pixel.lanes:
; CHECK-NEXT: %lane = phi i64 [ 0, %pixel ], [ %lane.next, %pixel.lanes.next ]
; CHECK-NEXT: [[PX:%.*]] = add nuw nsw i64 %idx, %lane
; CHECK-NEXT: %p = getelementptr inbounds float, ptr %in, i64 [[PX]]
; CHECK-NEXT: %x.f = load float, ptr %p
; CHECK-NEXT: %x = fpext float %x.f to double
; CHECK-NEXT: [[S0:%.*]] = getelementptr inbounds [64 x double], ptr %sum.slot, i64 0, i64 %lane
; CHECK-NEXT: store double 0.000000e+00, ptr [[S0]]
; CHECK-NEXT: br label %pixel.lanes.next
; CHECK: pixel.lanes.next:
; CHECK-NEXT: %lane.next = add nuw nsw i64 %lane, 1
; CHECK-NEXT: [[MORE:%.*]] = icmp ult i64 %lane.next, %lanes
; CHECK-NEXT: br i1 [[MORE]], label %pixel.lanes, label %pixel.strip, !llvm.loop [[LANELOOP:![0-9]+]]
; The loop's control runs once per strip.
; CHECK: loop:
; CHECK-NEXT: %k = phi double [ 0.000000e+00, %pixel.strip ], [ %k.next, %body.strip ]
; CHECK-NEXT: %c = fcmp olt double %k, %n
; CHECK-NEXT: br i1 %c, label %body, label %latch
; CHECK: body:
; CHECK-NEXT: %k.next = fadd double %k, 1.000000e+00
; CHECK-NEXT: br label %body.lanes
; CHECK: body.lanes:
; CHECK: [[PX:%.*]] = add nuw nsw i64 %idx, [[LANE:%.*]]
; CHECK-NEXT: [[P:%.*]] = getelementptr inbounds float, ptr %in, i64 [[PX]]
; CHECK-NEXT: [[XF:%.*]] = load float, ptr [[P]]
; CHECK-NEXT: [[X:%.*]] = fpext float [[XF]] to double
; CHECK-NEXT: [[S:%.*]] = getelementptr inbounds [64 x double], ptr %sum.slot, i64 0, i64 [[LANE]]
; CHECK-NEXT: [[SUM:%.*]] = load double, ptr [[S]]
; CHECK-NEXT: %t = fmul double [[X]], %k
; CHECK-NEXT: %sum.next = fadd double [[SUM]], %t
; CHECK-NEXT: [[S:%.*]] = getelementptr inbounds [64 x double], ptr %sum.slot, i64 0, i64 [[LANE]]
; CHECK-NEXT: store double %sum.next, ptr [[S]]
; CHECK: latch:
; CHECK-NEXT: %idx.next = add nuw nsw i64 %idx, 64
; CHECK-NEXT: %more = icmp slt i64 %idx.next, %end
; CHECK: latch.lanes:
; CHECK: [[S:%.*]] = getelementptr inbounds [64 x double], ptr %sum.slot, i64 0, i64 [[LANE:%.*]]
; CHECK-NEXT: [[SUM:%.*]] = load double, ptr [[S]]
; CHECK: store double [[SUM]], ptr
; CHECK: latch.strip:
; CHECK-NEXT: br i1 %more, label %pixel, label %exit
define void @uniform_loop(ptr noalias %in, ptr noalias %out, double %n,
                          i64 %begin, i64 %end) {
entry:
  br label %pixel
pixel:
  %idx = phi i64 [ %begin, %entry ], [ %idx.next, %latch ]
  %p = getelementptr inbounds float, ptr %in, i64 %idx
  %x.f = load float, ptr %p
  %x = fpext float %x.f to double
  br label %loop
loop:
  %k = phi double [ 0.0, %pixel ], [ %k.next, %body ]
  %sum = phi double [ 0.0, %pixel ], [ %sum.next, %body ]
  %c = fcmp olt double %k, %n
  br i1 %c, label %body, label %latch
body:
  %t = fmul double %x, %k
  %sum.next = fadd double %sum, %t
  %k.next = fadd double %k, 1.0
  br label %loop
latch:
  %q = getelementptr inbounds double, ptr %out, i64 %idx
  store double %sum, ptr %q
  %idx.next = add nuw nsw i64 %idx, 1
  %more = icmp slt i64 %idx.next, %end
  br i1 %more, label %pixel, label %exit
exit:
  ret void
}

; A per-pixel branch after the loop moves, with the blocks it controls,
; into one lane loop that ends where its paths join; the phi there becomes
; a slot stored on each path.
; CHECK-LABEL: define void @branch_after_loop(
; CHECK: entry:
; CHECK-DAG: %r.slot = alloca [64 x double]
; CHECK-DAG: %sum.slot = alloca [64 x double]
; CHECK: after:
; CHECK-NEXT: br label %after.lanes
; CHECK: after.lanes:
; CHECK: %pos = fcmp ogt double
; CHECK-NEXT: br i1 %pos, label %then, label %after.edge
; CHECK: after.lanes.next:
; CHECK: br i1 {{%.*}}, label %after.lanes, label %after.strip
; CHECK: after.strip:
; CHECK-NEXT: br label %latch
; CHECK: then:
; CHECK-NEXT: %sq = call double @llvm.sqrt.f64(double
; CHECK-NEXT: [[S:%.*]] = getelementptr inbounds [64 x double], ptr %r.slot
; CHECK-NEXT: store double %sq, ptr [[S]]
; CHECK-NEXT: br label %after.lanes.next
; CHECK: after.edge:
; CHECK: store double 0.000000e+00, ptr
; CHECK-NEXT: br label %after.lanes.next
; CHECK: latch:
; CHECK-NOT: phi
; CHECK: latch.lanes:
; CHECK: load double, ptr {{%.*}}
; CHECK: store double
define void @branch_after_loop(ptr noalias %in, ptr noalias %out, i32 %n,
                               i64 %begin, i64 %end) {
entry:
  br label %pixel
pixel:
  %idx = phi i64 [ %begin, %entry ], [ %idx.next, %latch ]
  %p = getelementptr inbounds double, ptr %in, i64 %idx
  %x = load double, ptr %p
  br label %loop
loop:
  %k = phi i32 [ 0, %pixel ], [ %k.next, %loop ]
  %sum = phi double [ %x, %pixel ], [ %sum.next, %loop ]
  %sum.next = fmul double %sum, %x
  %k.next = add i32 %k, 1
  %c = icmp slt i32 %k.next, %n
  br i1 %c, label %loop, label %after
after:
  %pos = fcmp ogt double %sum.next, 0.0
  br i1 %pos, label %then, label %latch
then:
  %sq = call double @llvm.sqrt.f64(double %sum.next)
  br label %latch
latch:
  %r = phi double [ %sq, %then ], [ 0.0, %after ]
  %q = getelementptr inbounds double, ptr %out, i64 %idx
  store double %r, ptr %q
  %idx.next = add nuw nsw i64 %idx, 1
  %more = icmp slt i64 %idx.next, %end
  br i1 %more, label %pixel, label %exit
exit:
  ret void
}

; Left alone: a trip count that depends on the pixel.
; CHECK-LABEL: define void @varying_trip_count(
; CHECK-NOT: lanes
; CHECK: ret void
define void @varying_trip_count(ptr noalias %in, ptr noalias %out,
                                i64 %begin, i64 %end) {
entry:
  br label %pixel
pixel:
  %idx = phi i64 [ %begin, %entry ], [ %idx.next, %latch ]
  %p = getelementptr inbounds double, ptr %in, i64 %idx
  %x = load double, ptr %p
  br label %loop
loop:
  %k = phi double [ 0.0, %pixel ], [ %k.next, %loop ]
  %k.next = fadd double %k, 1.0
  %c = fcmp olt double %k.next, %x
  br i1 %c, label %loop, label %latch
latch:
  %q = getelementptr inbounds double, ptr %out, i64 %idx
  store double %k.next, ptr %q
  %idx.next = add nuw nsw i64 %idx, 1
  %more = icmp slt i64 %idx.next, %end
  br i1 %more, label %pixel, label %exit
exit:
  ret void
}

; Left alone: a loop entered under a per-pixel branch.
; CHECK-LABEL: define void @loop_under_branch(
; CHECK-NOT: lanes
; CHECK: ret void
define void @loop_under_branch(ptr noalias %in, ptr noalias %out, i32 %n,
                               i64 %begin, i64 %end) {
entry:
  br label %pixel
pixel:
  %idx = phi i64 [ %begin, %entry ], [ %idx.next, %latch ]
  %p = getelementptr inbounds double, ptr %in, i64 %idx
  %x = load double, ptr %p
  %pos = fcmp ogt double %x, 0.0
  br i1 %pos, label %loop, label %latch
loop:
  %k = phi i32 [ 0, %pixel ], [ %k.next, %loop ]
  %k.next = add i32 %k, 1
  %c = icmp slt i32 %k.next, %n
  br i1 %c, label %loop, label %latch
latch:
  %r = phi i32 [ 0, %pixel ], [ %k.next, %loop ]
  %q = getelementptr inbounds i32, ptr %out, i64 %idx
  store i32 %r, ptr %q
  %idx.next = add nuw nsw i64 %idx, 1
  %more = icmp slt i64 %idx.next, %end
  br i1 %more, label %pixel, label %exit
exit:
  ret void
}

; Left alone: the loop reads what it writes, so pixels may not be reordered.
; CHECK-LABEL: define void @reads_what_it_writes(
; CHECK-NOT: lanes
; CHECK: ret void
define void @reads_what_it_writes(ptr noalias %buf, i32 %n, i64 %begin,
                                  i64 %end) {
entry:
  br label %pixel
pixel:
  %idx = phi i64 [ %begin, %entry ], [ %idx.next, %latch ]
  %prev = getelementptr inbounds double, ptr %buf, i64 %begin
  %x = load double, ptr %prev
  br label %loop
loop:
  %k = phi i32 [ 0, %pixel ], [ %k.next, %loop ]
  %k.next = add i32 %k, 1
  %c = icmp slt i32 %k.next, %n
  br i1 %c, label %loop, label %latch
latch:
  %q = getelementptr inbounds double, ptr %buf, i64 %idx
  store double %x, ptr %q
  %idx.next = add nuw nsw i64 %idx, 1
  %more = icmp slt i64 %idx.next, %end
  br i1 %more, label %pixel, label %exit
exit:
  ret void
}

declare double @llvm.sqrt.f64(double)

; Lane loops are vectorized with a masked last iteration.
; CHECK: [[LANELOOP]] = distinct !{[[LANELOOP]], [[PRED:![0-9]+]]}
; CHECK: [[PRED]] = !{!"llvm.loop.vectorize.predicate.enable", i1 true}
