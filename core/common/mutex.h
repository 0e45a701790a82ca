// Mutexes whose locking Clang's thread-safety analysis checks (-Wthread-safety, scripts/check-thread-safety.sh):
// a member annotated FLEETSLAM_GUARDED_BY(mu_) may only be touched with mu_ held, a function annotated
// FLEETSLAM_REQUIRES(mu_) only be called with it held, FLEETSLAM_EXCLUDES(mu_) only without. With other
// compilers the annotations expand to nothing and these are plain std::mutex / std::shared_mutex.
// (The annotations are Clang's documented ones: clang.llvm.org/docs/ThreadSafetyAnalysis.html.)
#pragma once

#include <chrono>
#include <condition_variable>
#include <mutex>
#include <shared_mutex>

#if defined(__clang__)
#define FLEETSLAM_THREAD_ANNOTATION(x) __attribute__((x))
#else
#define FLEETSLAM_THREAD_ANNOTATION(x)
#endif

#define FLEETSLAM_CAPABILITY(x) FLEETSLAM_THREAD_ANNOTATION(capability(x))
#define FLEETSLAM_SCOPED_CAPABILITY FLEETSLAM_THREAD_ANNOTATION(scoped_lockable)
#define FLEETSLAM_GUARDED_BY(x) FLEETSLAM_THREAD_ANNOTATION(guarded_by(x))
#define FLEETSLAM_PT_GUARDED_BY(x) FLEETSLAM_THREAD_ANNOTATION(pt_guarded_by(x))
#define FLEETSLAM_ACQUIRED_BEFORE(...) FLEETSLAM_THREAD_ANNOTATION(acquired_before(__VA_ARGS__))
#define FLEETSLAM_REQUIRES(...) FLEETSLAM_THREAD_ANNOTATION(requires_capability(__VA_ARGS__))
#define FLEETSLAM_REQUIRES_SHARED(...) FLEETSLAM_THREAD_ANNOTATION(requires_shared_capability(__VA_ARGS__))
#define FLEETSLAM_ACQUIRE(...) FLEETSLAM_THREAD_ANNOTATION(acquire_capability(__VA_ARGS__))
#define FLEETSLAM_ACQUIRE_SHARED(...) FLEETSLAM_THREAD_ANNOTATION(acquire_shared_capability(__VA_ARGS__))
#define FLEETSLAM_RELEASE(...) FLEETSLAM_THREAD_ANNOTATION(release_capability(__VA_ARGS__))
#define FLEETSLAM_RELEASE_SHARED(...) FLEETSLAM_THREAD_ANNOTATION(release_shared_capability(__VA_ARGS__))
#define FLEETSLAM_RELEASE_GENERIC(...) FLEETSLAM_THREAD_ANNOTATION(release_generic_capability(__VA_ARGS__))
#define FLEETSLAM_EXCLUDES(...) FLEETSLAM_THREAD_ANNOTATION(locks_excluded(__VA_ARGS__))
#define FLEETSLAM_NO_THREAD_SAFETY_ANALYSIS FLEETSLAM_THREAD_ANNOTATION(no_thread_safety_analysis)

namespace fleetslam {

class CondVar;

class FLEETSLAM_CAPABILITY("mutex") Mutex {
 public:
  Mutex() = default;
  Mutex(const Mutex&) = delete;
  Mutex& operator=(const Mutex&) = delete;
  void Lock() FLEETSLAM_ACQUIRE() { mu_.lock(); }
  void Unlock() FLEETSLAM_RELEASE() { mu_.unlock(); }

 private:
  friend class CondVar;
  std::mutex mu_;
};

// Holds a Mutex for its scope.
class FLEETSLAM_SCOPED_CAPABILITY MutexLock {
 public:
  explicit MutexLock(Mutex* mu) FLEETSLAM_ACQUIRE(mu) : mu_(mu) { mu_->Lock(); }
  ~MutexLock() FLEETSLAM_RELEASE() { mu_->Unlock(); }
  MutexLock(const MutexLock&) = delete;
  MutexLock& operator=(const MutexLock&) = delete;

 private:
  Mutex* const mu_;
};

// A condition variable waited on with a Mutex held (it is released while waiting and held again on return).
class CondVar {
 public:
  void Wait(Mutex* mu) FLEETSLAM_REQUIRES(mu) {
    std::unique_lock<std::mutex> lock(mu->mu_, std::adopt_lock);
    cv_.wait(lock);
    lock.release();
  }
  // False when `deadline` passed (the caller re-checks its condition either way).
  bool WaitUntil(Mutex* mu, std::chrono::steady_clock::time_point deadline) FLEETSLAM_REQUIRES(mu) {
    std::unique_lock<std::mutex> lock(mu->mu_, std::adopt_lock);
    const bool notified = cv_.wait_until(lock, deadline) == std::cv_status::no_timeout;
    lock.release();
    return notified;
  }
  void NotifyOne() { cv_.notify_one(); }
  void NotifyAll() { cv_.notify_all(); }

 private:
  std::condition_variable cv_;
};

// A readers-writer mutex: many readers, or one writer.
class FLEETSLAM_CAPABILITY("shared_mutex") SharedMutex {
 public:
  SharedMutex() = default;
  SharedMutex(const SharedMutex&) = delete;
  SharedMutex& operator=(const SharedMutex&) = delete;
  void Lock() FLEETSLAM_ACQUIRE() { mu_.lock(); }
  void Unlock() FLEETSLAM_RELEASE() { mu_.unlock(); }
  void ReaderLock() FLEETSLAM_ACQUIRE_SHARED() { mu_.lock_shared(); }
  void ReaderUnlock() FLEETSLAM_RELEASE_SHARED() { mu_.unlock_shared(); }

 private:
  std::shared_mutex mu_;
};

class FLEETSLAM_SCOPED_CAPABILITY WriterLock {
 public:
  explicit WriterLock(SharedMutex* mu) FLEETSLAM_ACQUIRE(mu) : mu_(mu) { mu_->Lock(); }
  ~WriterLock() FLEETSLAM_RELEASE() { mu_->Unlock(); }
  WriterLock(const WriterLock&) = delete;
  WriterLock& operator=(const WriterLock&) = delete;

 private:
  SharedMutex* const mu_;
};

class FLEETSLAM_SCOPED_CAPABILITY ReaderLock {
 public:
  explicit ReaderLock(SharedMutex* mu) FLEETSLAM_ACQUIRE_SHARED(mu) : mu_(mu) { mu_->ReaderLock(); }
  ~ReaderLock() FLEETSLAM_RELEASE_GENERIC() { mu_->ReaderUnlock(); }
  ReaderLock(const ReaderLock&) = delete;
  ReaderLock& operator=(const ReaderLock&) = delete;

 private:
  SharedMutex* const mu_;
};

}  // namespace fleetslam
