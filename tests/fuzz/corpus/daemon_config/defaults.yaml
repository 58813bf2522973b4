controller: LQ
