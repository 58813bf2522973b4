realtime: {period_s: 2.0e-4}
